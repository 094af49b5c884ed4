# Task: tasks/00-pick-and-place.toml
# Expect: met
# Poses as lists, an approach pose built by star-unpacking slices, a copy as [*p[:3], *p[3:]].
SAFE_DISTANCE = 0.3


def above(pose, height=SAFE_DISTANCE):
    """The same pose, `height` metres higher."""
    return [*pose[:2], pose[2] + height, *pose[3:]]


check_gripper()
for order, name in enumerate(["brick_1", "brick_2", "brick_3"], start=1):
    pick = get_pick_position(name)
    grasp = [*pick[:3], *pick[3:]]  # a copy, so the original stays untouched
    move_to(above(grasp))
    move_to(grasp)
    close_gripper()
    move_to(above(grasp))

    place = get_place_position(order, name)
    move_to(above(place))
    move_to(place)
    open_gripper()
    move_to(above(place))
    print(f"{name}: placed at {[round(v, 3) for v in place[:3]]}")
go_home()
