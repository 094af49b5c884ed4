# Task: tasks/01-brick-wall.toml
# Expect: not met
# range(12) instead of range(1, 13): brick_0 is no object, LookupError, uncaught.
SAFE_DISTANCE = 0.3
poses = [(get_pick_position(f"brick_{i}"), i) for i in range(12)]
check_gripper()
for pick, i in poses:
    move_to([pick[0], pick[1], pick[2] + SAFE_DISTANCE, *pick[3:]])
go_home()
