# Reference program for tasks/00-pick-and-place.toml.
SAFE_DISTANCE = 0.3


def above(pose, height):
    return [pose[0], pose[1], pose[2] + height, pose[3], pose[4], pose[5]]


def pick(name):
    pose = get_pick_position(name)
    move_to(above(pose, SAFE_DISTANCE))
    move_to(pose)
    close_gripper()
    move_to(above(pose, SAFE_DISTANCE))


def place(order, name):
    pose = get_place_position(order, name)
    move_to(above(pose, SAFE_DISTANCE))
    move_to(pose)
    open_gripper()
    move_to(above(pose, SAFE_DISTANCE))


check_gripper()
for order, name in enumerate(["brick_1", "brick_2", "brick_3"], start=1):
    pick(name)
    place(order, name)
    print(f"placed {name} (step {order})")
go_home()
