# The object database: every graspable object known in this cell.
# shape: box (size = full x y z), cylinder (size = diameter, height) or cup (diameter, height).
# tag: AprilTag 36h11 id printed on the top face (tag_size = black square edge, m).
# grasp: hints for the grasp planner (axis of symmetry, jaw width, approach direction).
objects:
  red_cup:
    class: cup
    colour: red
    shape: cup
    size: [0.07, 0.09]
    mass: 0.15
    tag: 0
    tag_size: 0.03
    grasp: {axis: z, width: 0.07, approach: top}
  blue_cup:
    class: cup
    colour: blue
    shape: cup
    size: [0.07, 0.09]
    mass: 0.15
    tag: 1
    tag_size: 0.03
    grasp: {axis: z, width: 0.07, approach: top}
  green_box:
    class: box
    colour: green
    shape: box
    size: [0.05, 0.05, 0.05]
    mass: 0.2
    tag: 2
    tag_size: 0.024
    grasp: {axis: z, width: 0.05, approach: top}
  yellow_box:
    class: box
    colour: yellow
    shape: box
    size: [0.06, 0.04, 0.05]
    mass: 0.18
    tag: 3
    tag_size: 0.022
    grasp: {axis: z, width: 0.04, approach: top}
  orange_cylinder:
    class: cylinder
    colour: orange
    shape: cylinder
    size: [0.05, 0.10]
    mass: 0.2
    tag: 4
    tag_size: 0.022
    grasp: {axis: z, width: 0.05, approach: top}
  red_box:
    class: box
    colour: red
    shape: box
    size: [0.05, 0.05, 0.05]
    mass: 0.2
    tag: 5
    tag_size: 0.024
    grasp: {axis: z, width: 0.05, approach: top}

colours:
  red: [0.85, 0.12, 0.10]
  blue: [0.12, 0.25, 0.85]
  green: [0.10, 0.65, 0.20]
  yellow: [0.95, 0.82, 0.10]
  orange: [0.95, 0.50, 0.08]
