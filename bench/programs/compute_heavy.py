# Compute-heavy: lays out a running-bond wall and checks every pair of bricks for
# overlap, then sums a two-link arm's reach over the layout, in pure Python (two robot
# calls in all). What an LLM's program spends when it plans before it acts.
import math

LENGTH = 0.2
HEIGHT = 0.06


def layout(rows, per_row):
    bricks = []
    for row in range(rows):
        offset = LENGTH / 2 if row % 2 else 0.0
        for i in range(per_row):
            bricks.append((i * LENGTH + offset, row * HEIGHT))
    return bricks


def overlaps(a, b):
    return abs(a[0] - b[0]) < LENGTH - 1e-9 and abs(a[1] - b[1]) < HEIGHT - 1e-9


def reach(x, y):
    upper, fore = 0.45, 0.40
    d = math.sqrt(x * x + y * y)
    c = (d * d - upper * upper - fore * fore) / (2 * upper * fore)
    c = max(-1.0, min(1.0, c))
    return math.acos(c) + math.atan2(y, x)


start = get_current_pose()
overlapping = 0
angles = 0.0
for trial in range(6):
    bricks = layout(8, 12)
    for i in range(len(bricks)):
        for j in range(i + 1, len(bricks)):
            if overlaps(bricks[i], bricks[j]):
                overlapping += 1
    for x, y in bricks:
        angles += reach(0.3 + x / 4, 0.1 + y)
print(overlapping, round(angles, 6))
end = get_current_pose()
