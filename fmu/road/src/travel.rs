//! Where a car is along its road. The speed is an input that a master holds
//! between communication points, so the distance is piecewise linear in
//! time: one segment from the last change of speed on. The rear wheels are
//! a wheelbase behind the front ones, so they meet the front's road where
//! the front wheels met it, however the speed changed in between.

/// The distance travelled by the front wheels and the speed, m and m/s.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Travel {
    /// Forward speed since `since`, m/s; always > 0.
    pub speed: f64,
    /// When the speed last changed (or the run started), s.
    since: f64,
    /// The front wheels' distance at `since`, m.
    at: f64,
    /// The front wheels' distance at the road step's time, m: kept when the
    /// speed changes after the step, so that the rear wheels still meet the
    /// step where the front ones did. Meaningless while the step lies in
    /// the current segment.
    step_at: f64,
}

impl Travel {
    /// At constant `speed` since t = 0 from distance 0: the front wheels are
    /// at `speed * t`.
    pub fn new(speed: f64) -> Self {
        Travel {
            speed,
            since: 0.0,
            at: 0.0,
            step_at: 0.0,
        }
    }

    /// Starts a run at `time`: the car has driven at its speed since t = 0,
    /// so its road at `time` is the one a constant speed reaches.
    pub fn start(&mut self, time: f64) {
        *self = Travel {
            since: time,
            at: self.speed * time,
            ..Travel::new(self.speed)
        };
    }

    /// The speed changes to `speed` at `time`; `step_time` is when the
    /// front wheels reach the road step.
    pub fn set_speed(&mut self, speed: f64, time: f64, step_time: f64) {
        if self.since <= step_time && step_time < time {
            self.step_at = self.front(step_time);
        }
        self.at = self.front(time);
        self.since = time;
        self.speed = speed;
    }

    /// Distance of the front wheels at `time` (in the current segment), m.
    pub fn front(&self, time: f64) -> f64 {
        self.at + self.speed * (time - self.since)
    }

    /// Distance of the rear wheels at `time`, `wheelbase` behind, m.
    /// Written as the front's distance `wheelbase / speed` earlier: the same
    /// number, and at constant speed from t = 0 the same bits as
    /// `speed * (t - wheelbase / speed)`.
    pub fn rear(&self, time: f64, wheelbase: f64) -> f64 {
        self.rear_lagging(time, self.lag(wheelbase))
    }

    /// How long the rear wheels take to reach where the front ones are, at
    /// the current speed, s.
    pub fn lag(&self, wheelbase: f64) -> f64 {
        wheelbase / self.speed
    }

    /// Distance of the rear wheels at `time`, [`Travel::lag`] `lag` behind
    /// the front ones, m: [`Travel::rear`] with its division done once.
    pub fn rear_lagging(&self, time: f64, lag: f64) -> f64 {
        self.at + self.speed * ((time - self.since) - lag)
    }

    /// When the rear wheels reach the place the front wheels were at
    /// `step_time`, as far as the current speed says, s.
    pub fn rear_step_time(&self, step_time: f64, wheelbase: f64) -> f64 {
        if self.since <= step_time {
            step_time + wheelbase / self.speed
        } else {
            self.since + (self.step_at + wheelbase - self.at) / self.speed
        }
    }

    /// What an FMU state holds beside the speed: `[since, at, step_at]`.
    pub fn hidden(&self) -> [f64; 3] {
        [self.since, self.at, self.step_at]
    }

    pub fn set_hidden(&mut self, [since, at, step_at]: [f64; 3]) {
        self.since = since;
        self.at = at;
        self.step_at = step_at;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn constant_speed_is_speed_times_time() {
        let travel = Travel::new(13.0);
        for t in [0.0, 0.37, 21.9, 1e4] {
            assert_eq!(travel.front(t), 13.0 * t);
            assert_eq!(travel.rear(t, 2.6), 13.0 * (t - 2.6 / 13.0));
        }
        assert_eq!(travel.rear_step_time(22.0, 2.6), 22.0 + 2.6 / 13.0);
    }

    #[test]
    fn a_start_time_places_the_car_where_its_speed_took_it() {
        let mut travel = Travel::new(10.0);
        travel.start(5.0);
        assert_eq!(travel.front(5.0), 50.0);
        assert!((travel.front(7.0) - 70.0).abs() < 1e-12);
    }

    #[test]
    fn the_distance_follows_the_speed() {
        let mut travel = Travel::new(10.0);
        travel.set_speed(20.0, 2.0, 100.0);
        assert_eq!(travel.front(2.0), 20.0);
        assert_eq!(travel.front(3.0), 40.0);
        assert!((travel.rear(3.0, 2.5) - 37.5).abs() < 1e-12);
    }

    #[test]
    fn the_rear_wheels_meet_the_step_where_the_front_ones_did() {
        let (step_time, wheelbase) = (4.0, 3.0);
        let mut travel = Travel::new(10.0);
        // The front wheels reach the step at 40 m; the speed halves just
        // after, before the rear wheels get there.
        travel.set_speed(5.0, 4.1, step_time);
        let rear = travel.rear_step_time(step_time, wheelbase);
        assert!((travel.rear(rear, wheelbase) - 40.0).abs() < 1e-12);
        assert!((rear - (4.1 + 2.0 / 5.0)).abs() < 1e-12);
        // A second change keeps the step's place.
        travel.set_speed(1.0, 4.2, step_time);
        let rear = travel.rear_step_time(step_time, wheelbase);
        assert!((travel.rear(rear, wheelbase) - 40.0).abs() < 1e-12);
    }
}
