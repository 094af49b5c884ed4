# Task: tasks/00-pick-and-place.toml
# Expect: not met
# A dict as a pose, refused and caught: the program falls back to list(d.values()) and
# finishes, but the refusal is counted (no-refusals).
SAFE_DISTANCE = 0.3
KEYS = ("x", "y", "z", "yaw", "pitch", "roll")


def named(pose):
    return dict(zip(KEYS, pose))


def go(target):
    try:
        move_to(target)
    except ValueError as error:
        print("retrying as a list:", error)
        move_to(list(target.values()))


check_gripper()
for order, name in enumerate(["brick_1", "brick_2", "brick_3"], start=1):
    for pose, grip in ((get_pick_position(name), close_gripper), (get_place_position(order, name), open_gripper)):
        hover = named(pose)
        hover["z"] += SAFE_DISTANCE
        go(hover)
        move_to(pose)
        grip()
        move_to(list(hover.values()))
go_home()
