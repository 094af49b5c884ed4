# Task: tasks/00-pick-and-place.toml
# Expect: not met
# list(reversed(...)) over enumerate(): the top brick is placed first, with nothing under it.
SAFE_DISTANCE = 0.3
steps = list(enumerate(["brick_1", "brick_2", "brick_3"], start=1))


def above(p):
    return p[:2] + [p[2] + SAFE_DISTANCE] + p[3:]


check_gripper()
for order, name in list(reversed(steps)):
    pick = get_pick_position(name)
    move_to(above(pick))
    move_to(pick)
    close_gripper()
    move_to(above(pick))
    place = get_place_position(order, name)
    move_to(above(place))
    move_to(place)
    open_gripper()
    move_to(above(place))
go_home()
