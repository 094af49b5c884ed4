# Reference program for tasks/06-floor-tiles.toml.
SAFE_DISTANCE = 0.3


def above(pose, height):
    return [pose[0], pose[1], pose[2] + height, pose[3], pose[4], pose[5]]


for i in range(1, 17):
    name = f"tile_{i}"
    pick = get_pick_position(name)
    move_to(above(pick, SAFE_DISTANCE))
    move_to(pick)
    turn_on_suction_pump()
    move_to(above(pick, SAFE_DISTANCE))

    place = get_place_position(i, name)
    move_to(above(place, SAFE_DISTANCE))
    move_to(place)
    turn_off_suction_pump()
    move_to(above(place, SAFE_DISTANCE))

go_home()
