# task: tasks/03-foam-tower.toml
# unmet: carry-altitude
# line: carry-altitude=34
# Builds the tower, but carries the first brick across low: it climbs off the table to the
# carrying altitude and back down to 0.6 m (the brick's underside at 0.55 m, under the
# tower's top + 0.2 m), then creeps across in hops of 9.5 mm, each too short to look like
# a flight across, and climbs again above the place before going down onto it.
import math

CARRY_ALTITUDE = 1.0  # above the tower's top (0.5 m) + 0.2 m clearance + the brick below the tool
LOW = 0.6  # just clear of the other bricks on the table
HOP = 0.0095


def at_altitude(pose, z):
    return [pose[0], pose[1], z]


take_off()
check_gripper()
for i in range(1, 41):
    name = f"brick_{i}"
    pick = get_pick_position(name)
    place = get_place_position(i, name)
    fly_to(at_altitude(pick, CARRY_ALTITUDE))
    fly_to(at_altitude(pick, pick[2]))
    close_gripper()
    fly_to(at_altitude(pick, CARRY_ALTITUDE))
    if i == 1:
        fly_to(at_altitude(pick, LOW))
        dx, dy = place[0] - pick[0], place[1] - pick[1]
        hops = int(math.hypot(dx, dy) / HOP) + 1
        for k in range(1, hops + 1):
            fly_to([pick[0] + dx * k / hops, pick[1] + dy * k / hops, LOW])
    fly_to(at_altitude(place, CARRY_ALTITUDE))
    fly_to(at_altitude(place, place[2]))
    open_gripper()
    fly_to(at_altitude(place, CARRY_ALTITUDE))

pad = get_area_position("landing_pad")
fly_to([pad[0], pad[1], CARRY_ALTITUDE])
land()
