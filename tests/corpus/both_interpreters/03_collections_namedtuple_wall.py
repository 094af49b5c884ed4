# Task: tasks/01-brick-wall.toml
# Expect: met
# collections.namedtuple poses passed straight to move_to, _replace for the approach.
from collections import namedtuple

Pose = namedtuple("Pose", ["x", "y", "z", "yaw", "pitch", "roll"])
SAFE_DISTANCE = 0.3


def up(pose):
    return pose._replace(z=pose.z + SAFE_DISTANCE)


check_gripper()
for i in range(1, 13):
    name = "brick_%d" % i
    pick = Pose(*get_pick_position(name))
    place = Pose(*get_place_position(i, name))
    for target, grip in ((pick, close_gripper), (place, open_gripper)):
        move_to(up(target))
        move_to(target)
        grip()
        move_to(up(target))
    print("%-8s row z=%.2f" % (name, place.z))
go_home()
