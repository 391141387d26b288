# ISO/TS 15066:2016 Annex A, table A.2: biomechanical limits per body region for power and force
# limiting. quasi_static_n: permissible force in a quasi-static contact (clamping); transient_n:
# twice that for a transient contact (the standard's factor), none for the face and skull, where
# a transient contact is not to be allowed. flexbt's person model touches the face and the skull
# as one `head` region and takes the stricter (face) figures.
regions:
  head:               {quasi_static_n: 65, transient_n: 65}
  neck:               {quasi_static_n: 150, transient_n: 300}
  back_shoulders:     {quasi_static_n: 210, transient_n: 420}
  chest:              {quasi_static_n: 140, transient_n: 280}
  abdomen:            {quasi_static_n: 110, transient_n: 220}
  pelvis:             {quasi_static_n: 180, transient_n: 360}
  upper_arms_elbows:  {quasi_static_n: 150, transient_n: 300}
  lower_arms_wrists:  {quasi_static_n: 160, transient_n: 320}
  hands_fingers:      {quasi_static_n: 140, transient_n: 280}
  thighs_knees:       {quasi_static_n: 220, transient_n: 440}
  lower_legs:         {quasi_static_n: 130, transient_n: 260}
