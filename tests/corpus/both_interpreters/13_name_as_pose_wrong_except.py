# Task: tasks/00-pick-and-place.toml
# Expect: not met
# An object name where a pose goes, guarded by `except TypeError` (the refusal is a
# ValueError, so it is not caught).
check_gripper()
for name in ["brick_1", "brick_2", "brick_3"]:
    try:
        move_to(name)
    except TypeError:
        move_to(get_pick_position(name))
    close_gripper()
go_home()
