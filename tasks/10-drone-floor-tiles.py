# Reference program for tasks/10-drone-floor-tiles.toml.
SAFE_DISTANCE = 0.3


def above(pose, height):
    return [pose[0], pose[1], pose[2] + height]


take_off()
for i in range(1, 7):
    name = f"tile_{i}"
    pick = get_pick_position(name)
    fly_to(above(pick, SAFE_DISTANCE))
    fly_to(above(pick, 0))
    turn_on_suction_pump()
    fly_to(above(pick, SAFE_DISTANCE))

    place = get_place_position(i, name)
    fly_to(above(place, SAFE_DISTANCE))
    fly_to(above(place, 0))
    turn_off_suction_pump()
    fly_to(above(place, SAFE_DISTANCE))

pad = get_area_position("landing_pad")
fly_to([pad[0], pad[1], 1.0])
land()
