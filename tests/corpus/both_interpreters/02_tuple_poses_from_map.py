# Task: tasks/00-pick-and-place.toml
# Expect: met
# Poses as tuples made with tuple(map(float, ...)), approach poses by tuple concatenation.
SAFE_DISTANCE = 0.3
BRICKS = ("brick_1", "brick_2", "brick_3")


def as_pose(values):
    return tuple(map(float, values))


def lifted(pose):
    return pose[:2] + (pose[2] + SAFE_DISTANCE,) + pose[3:]


def visit(pose, action):
    move_to(lifted(pose))
    move_to(pose)
    action()
    move_to(lifted(pose))


check_gripper()
for order, name in enumerate(BRICKS, 1):
    pick = as_pose(get_pick_position(name))
    place = as_pose(get_place_position(order, name))
    assert isinstance(pick, tuple) and len(pick) == 6
    visit(pick, close_gripper)
    visit(place, open_gripper)
go_home()
print("done:", len(BRICKS), "bricks")
