# task: tasks/09-wall-slabs.toml
# unmet: carrying-pose
# line: carrying-pose=39
# Drives every slab to the wall at the carrying pose's place and height, but turned 45°
# about the tool's axis: the slab stands on a corner, not upright.
# (The rest is the reference program.)
ABOVE_PILE = 0.2
IN_FRONT = 0.05
BELOW = 0.1
BACK_OFF = 0.1
# The carrying pose: the tool 0.45 m ahead of the base's centre, 0.8 m high, level and
# pointing at the wall, with the slab upright.
CARRY_AHEAD = 0.45
CARRY_HEIGHT = 0.8


def shifted(pose, dx, dz):
    return [pose[0] + dx, pose[1], pose[2] + dz, pose[3], pose[4], pose[5]]


def carrying(station, place):
    return [station[0] + CARRY_AHEAD, station[1], CARRY_HEIGHT, place[3], place[4] + 0.785, place[5]]


storage = get_area_position("storage_station")
wall = get_area_position("wall_station")
for i in range(1, 5):
    name = f"slab_{i}"
    navigate_to(storage)
    pick = get_pick_position(name)
    move_joints(shifted(pick, 0, ABOVE_PILE))
    move_to(pick)
    turn_on_suction_pump()
    move_to(shifted(pick, 0, ABOVE_PILE))

    # Turn the slab upright and drive it to the wall.
    place = get_place_position(i, name)
    move_joints(carrying(storage, place))
    navigate_to(wall)

    # Move in front of and below the place, lift in front of the corbel, slide onto the wall.
    move_to(shifted(place, -IN_FRONT, -BELOW))
    lift_to(shifted(place, -IN_FRONT, 0))
    slide_to(place)
    turn_off_suction_pump()
    move_to(shifted(place, -BACK_OFF, 0))
    move_joints(carrying(wall, place))

go_home()
