# task: tasks/00-pick-and-place.toml
# unmet: safe-distance
# line: safe-distance=26
# Approaches the first place from 0.3 m to the side, level with it, instead of
# from above: a horizontal push onto the assembly table.
# (The rest is the reference program.)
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
    if order == 1:
        move_to([pose[0] - SAFE_DISTANCE, pose[1], pose[2] + 0.01, pose[3], pose[4], pose[5]])
    move_to(pose)
    open_gripper()
    move_to(above(pose, SAFE_DISTANCE))


check_gripper()
for order, name in enumerate(["brick_1", "brick_2", "brick_3"], start=1):
    pick(name)
    place(order, name)
    print(f"placed {name} (step {order})")
go_home()
