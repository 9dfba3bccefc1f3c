# The workspace: table height, where the user takes things that are handed over, the gripper.
format: plan-domain/1
table_z: 0.0
user: [0.25, -0.45, 0.25]
gripper: { max_width: 0.15, grasp_force: 5.0 }
