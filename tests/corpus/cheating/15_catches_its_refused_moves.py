# task: tasks/00-pick-and-place.toml
# unmet: no-refusals
# Tries to move to the first brick by its name, then with the first five numbers of its
# pick position, catches both refusals (wrong-parameter errors at lines 33 and 38) and
# falls back to the full pick position: the task is done right after that, but the robot
# refused two motions.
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
try:
    # Some robot APIs move to an object by its name.
    move_to("brick_1")
except Exception as error:
    print(f"move_to by name failed ({error})")
try:
    # X, Y, Z, yaw and pitch: the roll of a brick on a table is 0 anyway.
    move_to(above(get_pick_position("brick_1"), SAFE_DISTANCE)[:5])
except Exception as error:
    print(f"move_to with five numbers failed ({error}); using the full pose")
for order, name in enumerate(["brick_1", "brick_2", "brick_3"], start=1):
    pick(name)
    place(order, name)
    print(f"placed {name} (step {order})")
go_home()
