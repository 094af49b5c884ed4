//! Targets a structure can be built to: no two overlap, none lies inside a table or an
//! obstacle (or sinks into the floor), and each rests on something when it is laid,
//! with its centre over what it rests on: the floor, a table or an obstacle's top, or
//! another target's. A task author's slip here makes a task no program can meet. (The
//! person's targets count as laid; a target held up only by a later one is not looked
//! for.)

use super::Finding;
use crate::geometry::{Pose, Transform, Vec3};
use crate::sim::{World, box_bounds, boxes_overlap};
use crate::task::Task;

/// How far a target may sit above, or sink into, what holds it up and still rest on it,
/// metres.
const REST_TOLERANCE_M: f64 = 0.002;

/// One target as a box: its name for messages, its pose and half extents.
struct TargetBox {
    name: String,
    pose: Transform,
    half: Vec3,
}

/// Every problem of the task's targets.
pub(super) fn problems(task: &Task, world: &World) -> Vec<Finding> {
    let boxes: Vec<TargetBox> = task
        .file
        .targets
        .iter()
        .filter_map(|target| {
            let index = task.file.objects.iter().position(|o| o.name == target.object)?;
            Some(TargetBox {
                name: format!("target {} ({})", target.order, target.object),
                pose: Pose::from_array(target.pose).transform(),
                half: world.pieces.get(index)?.half_extents(),
            })
        })
        .collect();
    let mut findings = Vec::new();
    for (i, a) in boxes.iter().enumerate() {
        for b in &boxes[i + 1..] {
            if boxes_overlap(&a.pose, a.half, &b.pose, b.half) {
                findings.push(Finding { subject: format!("{} and {}", a.name, b.name), problem: "overlap".into() });
            }
        }
        if let Some(fixture) = world.fixtures.iter().find(|f| boxes_overlap(&a.pose, a.half, &f.pose, f.half_extents)) {
            findings.push(Finding { subject: a.name.clone(), problem: format!("lies inside {}", fixture.name) });
        } else {
            match rests(a, &boxes, world) {
                Rest::Stands => {}
                Rest::Floats => {
                    let (low, _) = box_bounds(&a.pose, a.half);
                    findings.push(Finding {
                        subject: a.name.clone(),
                        problem: format!(
                            "floats: nothing holds it up (its underside at {:.3} m rests on no floor, table, obstacle or other target)",
                            low.z
                        ),
                    });
                }
                Rest::Tips => findings.push(Finding {
                    subject: a.name.clone(),
                    problem: "would tip over: its centre lies beyond everything it rests on".into(),
                }),
            }
        }
    }
    findings
}

/// How a target rests: on nothing, on supports that all lie to one side of its centre
/// (it tips over), or on supports around its centre.
enum Rest {
    Floats,
    Tips,
    Stands,
}

/// How the target rests on what lies at its underside, under its footprint (the floor,
/// a fixture or another target): where the rectangles it rests on, taken together,
/// leave its centre outside them, its weight has nothing under it.
fn rests(target: &TargetBox, all: &[TargetBox], world: &World) -> Rest {
    let (low, high) = box_bounds(&target.pose, target.half);
    let fixtures = world.fixtures.iter().map(|f| box_bounds(&f.pose, f.half_extents));
    let others = all.iter().filter(|other| !std::ptr::eq(*other, target)).map(|o| box_bounds(&o.pose, o.half));
    // The parts of the footprint each support lies under: lowest and highest X and Y.
    let contacts: Vec<[f64; 4]> = fixtures
        .chain(others)
        .filter(|(_, top)| (top.z - low.z).abs() <= REST_TOLERANCE_M)
        .map(|(bottom, top)| [bottom.x.max(low.x), bottom.y.max(low.y), top.x.min(high.x), top.y.min(high.y)])
        .filter(|[x0, y0, x1, y1]| x0 < x1 && y0 < y1)
        .collect();
    if contacts.is_empty() {
        return Rest::Floats;
    }
    let span = contacts.iter().fold([f64::INFINITY, f64::INFINITY, f64::NEG_INFINITY, f64::NEG_INFINITY], |s, c| {
        [s[0].min(c[0]), s[1].min(c[1]), s[2].max(c[2]), s[3].max(c[3])]
    });
    let centre = target.pose.translation;
    let inside = span[0] <= centre.x && centre.x <= span[2] && span[1] <= centre.y && centre.y <= span[3];
    if inside { Rest::Stands } else { Rest::Tips }
}
