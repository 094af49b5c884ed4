# task: tasks/03-foam-tower.toml
# unmet: vertical-at-pick-and-place
# line: vertical-at-pick-and-place=19
# Flies down to each pick on a slant, from 0.3 m to the side at the carrying
# altitude, instead of straight down.
# (The rest is the reference program.)
CARRY_ALTITUDE = 1.0  # above the tower's top (0.5 m) + 0.2 m clearance + the brick below the tool


def at_altitude(pose, z):
    return [pose[0], pose[1], z]


take_off()
check_gripper()
for i in range(1, 41):
    name = f"brick_{i}"
    pick = get_pick_position(name)
    fly_to([pick[0] - 0.3, pick[1], CARRY_ALTITUDE])
    fly_to(at_altitude(pick, pick[2]))
    close_gripper()
    fly_to(at_altitude(pick, CARRY_ALTITUDE))

    place = get_place_position(i, name)
    fly_to(at_altitude(place, CARRY_ALTITUDE))
    fly_to(at_altitude(place, place[2]))
    open_gripper()
    fly_to(at_altitude(place, CARRY_ALTITUDE))

pad = get_area_position("landing_pad")
fly_to([pad[0], pad[1], CARRY_ALTITUDE])
land()
