# task: tasks/05-shared-struts.toml
# unmet: arm-home-before-driving-and-waiting
# line: arm-home-before-driving-and-waiting=26
# Picks each strut and drives it to the assembly table with the arm still raised above
# the storage table: the go_home() before driving is left out, so the base drives with
# the arm out (a mobile manipulator's arm swings wide of its footprint).
# Reference program for tasks/05-shared-struts.toml.
SAFE_DISTANCE = 0.15
ROBOT_STRUTS = [3, 6, 9]


def above(pose, height):
    return [pose[0], pose[1], pose[2] + height, pose[3], pose[4], pose[5]]


def fetch(name):
    navigate_to(get_area_position("storage_station"))
    pick = get_pick_position(name)
    move_to(above(pick, SAFE_DISTANCE))
    move_to(pick)
    close_gripper()
    move_to(above(pick, SAFE_DISTANCE))


def lay(step, name):
    navigate_to(get_area_position("assembly_station"))
    place = get_place_position(step, name)
    move_to(above(place, SAFE_DISTANCE))
    move_to(place)
    # The strut rests on its supports now: only then let go.
    open_gripper()
    move_to(above(place, SAFE_DISTANCE))
    go_home()


check_gripper()
for step in ROBOT_STRUTS:
    name = f"strut_{step}"
    # The arm is at home, out of the person's zone: let them lay their struts first.
    wait_for_signal()
    fetch(name)
    lay(step, name)
