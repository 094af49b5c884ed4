# Task: tasks/00-pick-and-place.toml
# Expect: met
# Waypoints as a list of tuples for compute_cartesian_path, a tuple of poses unpacked.
SAFE_DISTANCE = 0.3


def line(start, end):
    fraction = compute_cartesian_path([tuple(start), tuple(end)])
    if fraction < 1.0:
        raise RuntimeError(f"only {fraction:.0%} of the path")
    execute()


def legs(pose):
    top = tuple(pose[:2]) + (pose[2] + SAFE_DISTANCE,) + tuple(pose[3:])
    return top, tuple(pose)


check_gripper()
for order, name in enumerate(("brick_1", "brick_2", "brick_3"), start=1):
    top, bottom = legs(get_pick_position(name))
    move_to(top)
    line(top, bottom)
    close_gripper()
    line(bottom, top)
    top, bottom = legs(get_place_position(order, name))
    move_to(top)
    line(top, bottom)
    open_gripper()
    line(bottom, top)
go_home()
