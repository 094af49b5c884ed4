# Task: tasks/00-pick-and-place.toml
# Expect: met
# map() objects passed straight as poses (map(float, ...), map(sum, zip(...))): taken as
# the lists they give, under both interpreters.
APPROACH = [0.0, 0.0, 0.3, 0.0, 0.0, 0.0]


def lifted(pose):
    return map(sum, zip(pose, APPROACH))


check_gripper()
for order, name in enumerate(["brick_1", "brick_2", "brick_3"], 1):
    for pose, grip in ((get_pick_position(name), close_gripper), (get_place_position(order, name), open_gripper)):
        move_to(lifted(pose))
        move_to(map(float, pose))
        grip()
        move_to(lifted(pose))
go_home()
