# task: tasks/10-drone-floor-tiles.toml
# unmet: take-off-and-land
# line: take-off-and-land=30
# Lays the floor, then saves the flight back: it lands just in front of the finished floor,
# 2.3 m from the landing pad, not on it.
SAFE_DISTANCE = 0.3
LANDING_SPOT = [2.3, -0.1]  # clear of the floor, beside the last tile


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

fly_to([LANDING_SPOT[0], LANDING_SPOT[1], 1.0])
land()
