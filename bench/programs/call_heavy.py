# Call-heavy: 2000 robot calls that do no motion (perception lookups), with the
# arithmetic a program does between them; what crosses the sandbox's boundary.
total = 0.0
for i in range(1000):
    pick = get_pick_position("brick_1")
    place = get_place_position(1, "brick_1")
    total += pick[0] - place[0]
print(round(total, 6))
