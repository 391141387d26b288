# A 30-order shift for the fleet cell: parts shuttle between the stations and the tray,
# inspections after some moves, tool changes, and rush orders arriving during the shift.
# flexbt orders run examples/shift_30.yaml --robots 3 --json
orders:
- id: WO-001
  priority: 5
  steps:
  - seq: 1
    type: pick_and_place
    object: red_cup
    to: station_b
  - seq: 2
    type: quality_inspection
    object: red_cup
- id: WO-002
  priority: 5
  steps:
  - seq: 1
    type: pick_and_place
    object: blue_cup
    to: station_a
- id: WO-003
  priority: 5
  steps:
  - seq: 1
    type: pick_and_place
    object: green_box
    to: tray
- id: WO-004
  priority: 5
  steps:
  - seq: 1
    type: pick_and_place
    object: red_box
    to: station_a
  - seq: 2
    type: quality_inspection
    object: red_box
- id: WO-005
  priority: 5
  steps:
  - seq: 1
    type: pick_and_place
    object: red_cup
    to: tray
- id: WO-006
  priority: 5
  steps:
  - seq: 1
    type: pick_and_place
    object: blue_cup
    to: station_b
- id: WO-007
  priority: 5
  steps:
  - seq: 1
    type: pick_and_place
    object: green_box
    to: station_b
  - seq: 2
    type: quality_inspection
    object: green_box
- id: WO-008
  priority: 5
  steps:
  - seq: 1
    type: pick_and_place
    object: red_box
    to: tray
- id: WO-009
  priority: 5
  steps:
  - seq: 1
    type: pick_and_place
    object: red_cup
    to: station_a
- id: WO-010
  priority: 5
  steps:
  - seq: 1
    type: pick_and_place
    object: blue_cup
    to: tray
  - seq: 2
    type: quality_inspection
    object: blue_cup
- id: WO-011
  priority: 5
  steps:
  - seq: 1
    type: pick_and_place
    object: green_box
    to: station_a
- id: WO-012
  priority: 5
  steps:
  - seq: 1
    type: pick_and_place
    object: red_box
    to: station_b
- id: WO-013
  priority: 4
  steps:
  - seq: 1
    type: quality_inspection
    object: red_cup
  depends_on:
  - WO-001
- id: WO-014
  priority: 4
  steps:
  - seq: 1
    type: quality_inspection
    object: blue_cup
  depends_on:
  - WO-002
- id: WO-015
  priority: 4
  steps:
  - seq: 1
    type: quality_inspection
    object: green_box
- id: WO-016
  priority: 4
  steps:
  - seq: 1
    type: quality_inspection
    object: red_box
- id: WO-017
  priority: 4
  steps:
  - seq: 1
    type: quality_inspection
    object: red_cup
- id: WO-018
  priority: 4
  steps:
  - seq: 1
    type: quality_inspection
    object: blue_cup
- id: WO-019
  priority: 3
  steps:
  - seq: 1
    type: tool_change
    end_effector: suction
  - seq: 2
    type: tool_change
    end_effector: gripper
- id: WO-020
  priority: 3
  steps:
  - seq: 1
    type: tool_change
    end_effector: suction
  - seq: 2
    type: tool_change
    end_effector: gripper
- id: WO-021
  priority: 3
  steps:
  - seq: 1
    type: tool_change
    end_effector: suction
  - seq: 2
    type: tool_change
    end_effector: gripper
- id: WO-022
  priority: 3
  steps:
  - seq: 1
    type: tool_change
    end_effector: suction
  - seq: 2
    type: tool_change
    end_effector: gripper
arrivals:
- at_s: 40
  order:
    id: WO-023
    priority: 10
    steps:
    - seq: 1
      type: quality_inspection
      object: blue_cup
- at_s: 120
  order:
    id: WO-024
    priority: 7
    steps:
    - seq: 1
      type: quality_inspection
      object: green_box
- at_s: 200
  order:
    id: WO-025
    priority: 10
    steps:
    - seq: 1
      type: quality_inspection
      object: red_cup
- at_s: 260
  order:
    id: WO-026
    priority: 7
    steps:
    - seq: 1
      type: quality_inspection
      object: red_box
- at_s: 300
  order:
    id: WO-027
    priority: 10
    steps:
    - seq: 1
      type: quality_inspection
      object: blue_cup
- at_s: 340
  order:
    id: WO-028
    priority: 7
    steps:
    - seq: 1
      type: quality_inspection
      object: green_box
- at_s: 380
  order:
    id: WO-029
    priority: 10
    steps:
    - seq: 1
      type: quality_inspection
      object: red_cup
- at_s: 420
  order:
    id: WO-030
    priority: 7
    steps:
    - seq: 1
      type: quality_inspection
      object: red_box
