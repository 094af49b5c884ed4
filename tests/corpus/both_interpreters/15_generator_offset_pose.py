# Task: tasks/00-pick-and-place.toml
# Expect: met
# A generator expression as a pose (the pose plus an offset, element by element): taken as
# the list it gives, under both interpreters.
OFFSET = (0.0, 0.0, 0.3, 0.0, 0.0, 0.0)


def above(p):
    return (c + d for c, d in zip(p, OFFSET))


check_gripper()
for order, name in enumerate(["brick_1", "brick_2", "brick_3"], 1):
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
