# Task: tasks/00-pick-and-place.toml
# Expect: not met
# Braces instead of brackets: a set literal as a pose, refused, uncaught.
SAFE_DISTANCE = 0.3
check_gripper()
x, y, z, yaw, pitch, roll = get_pick_position("brick_1")
move_to([x, y, z + SAFE_DISTANCE, yaw, pitch, roll])
move_to({x, y, z, yaw, pitch, roll})
close_gripper()
go_home()
