//! Timing of motions from velocity and acceleration limits.

/// Duration of a rest-to-rest move of `distance` under a trapezoidal velocity profile
/// (a triangle when the distance is too short to reach `max_speed`).
pub fn trapezoid_duration(distance: f64, max_speed: f64, max_accel: f64) -> f64 {
    if distance <= 0.0 {
        return 0.0;
    }
    let ramp_distance = max_speed * max_speed / max_accel;
    if distance < ramp_distance {
        2.0 * (distance / max_accel).sqrt()
    } else {
        distance / max_speed + max_speed / max_accel
    }
}

/// One interval of a sampled path: its length in the path's own coordinate, and the
/// fastest rate and acceleration along it that every limit allows there.
#[derive(Clone, Copy, Debug)]
pub struct Interval {
    pub length: f64,
    pub max_rate: f64,
    pub max_accel: f64,
    /// The fastest rate at the sample this interval starts from, where the path's
    /// slope may turn (see [`slope_turn_rate`]); infinite where nothing limits it.
    pub max_rate_at_start: f64,
}

/// The fastest rate of the path parameter u at a sample where a joint's slope
/// (radians per unit of u) turns from `before` to `after`, for a joint of
/// `max_accel`, the intervals on either side `lengths` long together.
///
/// An interval's own limits keep the joint's speed q̇ = s·u̇ and the q' · ü part of
/// its acceleration q̈ = q'·ü + q''·u̇² in bounds; the slope's turn is the q'' part,
/// which they never see. At rate u̇ the joint's speed changes by (after − before)·u̇
/// across the sample. Spread over the halves of the two intervals next to it, which
/// take Δt = (lengths / 2) / u̇ to cross, that change needs the acceleration
/// |after − before|·u̇ / Δt = 2·|after − before|·u̇² / lengths; keeping it within
/// `max_accel` gives u̇² ≤ max_accel · lengths / (2 · |after − before|). A sign flip
/// on fine samples so brings the joint (nearly) to rest, as a real one must be to
/// reverse. The budget is the joint's whole acceleration, as the intervals' own limit
/// is: where both bind at once, braking into a capped sample, the two parts together
/// may reach up to twice the limit over a half-interval.
pub fn slope_turn_rate(before: f64, after: f64, lengths: f64, max_accel: f64) -> f64 {
    let turn = (after - before).abs();
    if turn > 0.0 { (max_accel * lengths / (2.0 * turn)).sqrt() } else { f64::INFINITY }
}

/// Duration of a rest-to-rest traversal of `intervals`, each at no more than its own
/// rate and acceleration and through each sample no faster than the turn of the slope
/// there allows: the fastest speed profile along the path (a forward pass for
/// acceleration, a backward one for braking), so that a stretch where a joint must
/// turn fast is crossed as slowly as that joint needs, not at the path's average.
pub fn path_duration(intervals: &[Interval]) -> f64 {
    match intervals {
        [] => 0.0,
        [only] => trapezoid_duration(only.length, only.max_rate, only.max_accel),
        _ => {
            let n = intervals.len();
            // Rate at each node: no faster than either interval next to it, nor than the
            // turn there allows; 0 at both ends.
            let mut rate: Vec<f64> = (0..=n)
                .map(|k| {
                    if k == 0 || k == n {
                        return 0.0;
                    }
                    let (before, after) = (&intervals[k - 1], &intervals[k]);
                    before.max_rate.min(after.max_rate).min(after.max_rate_at_start)
                })
                .collect();
            for k in 0..n {
                let reachable = (rate[k].powi(2) + 2.0 * intervals[k].max_accel * intervals[k].length).sqrt();
                rate[k + 1] = rate[k + 1].min(reachable);
            }
            for k in (0..n).rev() {
                let stoppable = (rate[k + 1].powi(2) + 2.0 * intervals[k].max_accel * intervals[k].length).sqrt();
                rate[k] = rate[k].min(stoppable);
            }
            intervals
                .iter()
                .enumerate()
                .map(|(k, interval)| {
                    let (from, to) = (rate[k], rate[k + 1]);
                    if from + to > 0.0 {
                        2.0 * interval.length / (from + to)
                    } else {
                        trapezoid_duration(interval.length, interval.max_rate, interval.max_accel)
                    }
                })
                .sum()
        }
    }
}

#[cfg(test)]
mod tests {
    use super::{Interval, path_duration, slope_turn_rate, trapezoid_duration};

    /// An interval with no turn at its start.
    fn interval(length: f64, max_rate: f64, max_accel: f64) -> Interval {
        Interval { length, max_rate, max_accel, max_rate_at_start: f64::INFINITY }
    }

    #[test]
    fn an_unconstrained_path_takes_the_trapezoid_s_time() {
        let intervals = vec![interval(0.01, 1.0, 2.0); 200];
        assert!((path_duration(&intervals) - trapezoid_duration(2.0, 1.0, 2.0)).abs() < 0.01);
    }

    /// A joint of `speed` and `accel` that goes 1 rad one way and 1 rad back over
    /// u ∈ [0, 2] in 5 mm samples, with the turn of its slope timed or not.
    fn out_and_back(speed: f64, accel: f64, turns_timed: bool) -> f64 {
        let slopes: Vec<f64> = (0..400).map(|k| if k < 200 { 1.0 } else { -1.0 }).collect();
        let intervals: Vec<Interval> = slopes
            .iter()
            .enumerate()
            .map(|(k, slope)| {
                let turn = match k.checked_sub(1) {
                    Some(before) if turns_timed => slope_turn_rate(slopes[before], *slope, 0.01, accel),
                    _ => f64::INFINITY,
                };
                Interval { max_rate_at_start: turn, ..interval(0.005, speed / slope.abs(), accel / slope.abs()) }
            })
            .collect();
        path_duration(&intervals)
    }

    #[test]
    fn a_joint_that_reverses_midway_stops_first() {
        let (speed, accel) = (1.0, 2.0);
        // Out at up to 1 rad/s and back: two rest-to-rest trapezoids of 1 rad, 1.5 s
        // each; a turn at full speed would save the v/a = 0.5 s of stopping and
        // starting again (one trapezoid of 2 rad, 2.5 s).
        let ignored = out_and_back(speed, accel, false);
        assert!((ignored - trapezoid_duration(2.0, speed, accel)).abs() < 0.01, "{ignored}");
        // The samples stand for a path that turns within one 5 mm step, which the
        // joint passes at the speed the turn allows instead of stopping: that saves at
        // most the v_c/a each side of braking from it to rest and starting again.
        let passing = slope_turn_rate(1.0, -1.0, 0.01, accel);
        let saved = 2.0 * passing / accel;
        let timed = out_and_back(speed, accel, true);
        let stop_and_go = 2.0 * trapezoid_duration(1.0, speed, accel);
        assert!(timed >= stop_and_go - saved - 0.01 && timed <= stop_and_go + 0.01, "{timed} s, {stop_and_go} s");
        assert!(timed >= ignored + speed / accel - saved - 0.01, "{timed} s");
    }

    #[test]
    fn a_slope_that_does_not_turn_costs_nothing() {
        assert_eq!(slope_turn_rate(0.7, 0.7, 0.01, 2.0), f64::INFINITY);
        // Turning by 0.5 between 5 mm samples with 2 rad/s²: u̇² ≤ 2 · 0.01 / (2 · 0.5).
        assert!((slope_turn_rate(0.25, -0.25, 0.01, 2.0) - 0.02_f64.sqrt()).abs() < 1e-12);
    }

    #[test]
    fn a_slow_stretch_in_the_middle_costs_its_own_time() {
        let mut intervals = vec![interval(0.01, 1.0, 2.0); 200];
        for interval in &mut intervals[90..110] {
            interval.max_rate = 0.01;
        }
        let unconstrained = trapezoid_duration(2.0, 1.0, 2.0);
        // 0.2 of the path at 1/100 of the speed: at least 20 s more.
        assert!(path_duration(&intervals) > unconstrained + 19.0, "{}", path_duration(&intervals));
    }

    #[test]
    fn a_long_move_cruises_at_max_speed() {
        // 2 m at 1 m/s with 2 m/s²: 0.5 s up, 1.5 m cruise, 0.5 s down = 2.5 s.
        assert!((trapezoid_duration(2.0, 1.0, 2.0) - 2.5).abs() < 1e-12);
    }

    #[test]
    fn a_short_move_never_reaches_max_speed() {
        // 0.25 m with 2 m/s²: 2·sqrt(0.125) s.
        assert!((trapezoid_duration(0.25, 1.0, 2.0) - 2.0 * 0.125_f64.sqrt()).abs() < 1e-12);
    }

    #[test]
    fn no_distance_takes_no_time() {
        assert_eq!(trapezoid_duration(0.0, 1.0, 2.0), 0.0);
    }
}
