//! How a run starts: at rest on the road in static equilibrium (the
//! default), dropped onto it with every state zero (the paper's runs), or
//! after a run-in as a car already driving, so that the first second looks
//! like any other of a drive.

#![forbid(unsafe_code)]

mod common;

use common::vr;
use fmu_export::{Fail, Slave};
use suspension::model::{CORNERS, Car, DOF, Outputs, Params};
use suspension::suspension::Suspension as Fmu;

/// A car on ISO 8608 roughness of `class` alone (no sine, no step), seed 1.
fn rough(class: i32, speed: f64) -> Car {
    let mut p = Params::default();
    p.road.amplitude = 0.0;
    p.road.class = class;
    p.road.seed = 1;
    p.start_on_road = true;
    let mut car = Car::new(p);
    car.set_speed(speed);
    car
}

/// Outputs every 10 ms from the current time for `duration` s.
fn drive(car: &mut Car, duration: f64) -> Vec<Outputs> {
    let mut out = vec![car.outputs()];
    for _ in 0..(duration / 0.01).round() as usize {
        car.advance(0.01).expect("finite");
        out.push(car.outputs());
    }
    out
}

/// The root mean square of `values`.
fn rms(values: impl Iterator<Item = f64>) -> f64 {
    let (sum, n) = values.fold((0.0, 0), |(sum, n), v| (sum + v * v, n + 1));
    (sum / n as f64).sqrt()
}

/// The largest ratio, over the wheels, of a wheel's peak acceleration in
/// the first 0.1 s to its r.m.s. over the 10 s after: a drop onto the road
/// shows as a peak no later second has. (A rough road's own peaks are
/// larger than a drop's, so peaks against peaks cannot see it.)
fn kick(out: &[Outputs]) -> f64 {
    let mut worst: f64 = 0.0;
    for i in 0..CORNERS {
        let peak = out[..=10]
            .iter()
            .map(|o| o.acc_wheel[i].abs())
            .fold(0.0, f64::max);
        let later = rms(out[10..1010].iter().map(|o| o.acc_wheel[i]));
        worst = worst.max(peak / later);
    }
    worst
}

/// How far the wheel furthest from the road under it is, m.
fn off_the_road(o: &Outputs) -> f64 {
    (0..CORNERS)
        .map(|i| (o.y[i] - o.road[i]).abs())
        .fold(0.0, f64::max)
}

/// The accelerations `[z'', theta'', phi'']` the body would have with every
/// velocity zero: the forces of the springs and actuators alone.
fn static_accelerations(car: &Car) -> Vec<f64> {
    let mut still = car.clone();
    still.state[DOF..].fill(0.0);
    let o = still.outputs();
    // theta'' and phi'' (times their cosines) from the corners: front left
    // minus rear left over the wheelbase, front right minus front left over
    // the track.
    let p = &car.params;
    let pitch = (o.acc_corner[0] - o.acc_corner[2]) / p.wheelbase();
    let roll = (o.acc_corner[1] - o.acc_corner[0]) / (p.c + p.d);
    vec![o.acc_body, pitch, roll]
}

/// ISO 8608 classes B, C and E at `speed`.
fn roads(speed: f64) -> impl Iterator<Item = (String, Car)> {
    [2, 3, 5]
        .map(|class| (format!("class {class}"), rough(class, speed)))
        .into_iter()
}

#[test]
fn a_car_started_on_the_road_stands_on_it_in_equilibrium_and_drives_off_without_a_kick() {
    for speed in [10.0, 25.0] {
        for (road, mut car) in roads(speed) {
            car.start().unwrap();
            let off = off_the_road(&car.outputs());
            assert!(
                off < 1e-4,
                "{road} at {speed} m/s: a wheel {off} m off the road"
            );
            assert_eq!(&car.state[DOF..], &[0.0; DOF], "at rest");
            let body = static_accelerations(&car);
            assert!(
                body.iter().all(|a| a.abs() < 1e-9),
                "{road} at {speed} m/s: the body's static accelerations are {body:?}"
            );
            let kick = kick(&drive(&mut car, 10.1));
            eprintln!("{road} at {speed} m/s: first 0.1 s / later r.m.s. {kick:.2}");
            assert!(
                kick <= 3.0,
                "{road} at {speed} m/s: a wheel's first 0.1 s peaks at {kick:.2} times its \
                 later r.m.s."
            );
        }
    }
}

#[test]
fn a_car_dropped_onto_the_road_is_off_it() {
    for speed in [10.0, 25.0] {
        for (road, mut car) in roads(speed) {
            car.params.start_on_road = false;
            car.start().unwrap();
            assert_eq!(car.state, [0.0; 14], "dropped: every state zero");
            let off = off_the_road(&car.outputs());
            let kick = kick(&drive(&mut car, 10.1));
            eprintln!("dropped, {road} at {speed} m/s: {off:.2e} m off, kick {kick:.2}");
            assert!(
                off > 1e-3,
                "{road} at {speed} m/s: only {off} m off the road"
            );
        }
    }
}

#[test]
fn on_a_road_in_one_plane_every_wheel_stands_on_it() {
    // The sine is the same under both wheels of an axle, so the four road
    // heights lie in a plane the body can follow without twisting.
    let mut p = Params::default();
    p.road.step_height = 0.02;
    p.road.step_time = 0.0;
    p.start_on_road = true;
    let mut car = Car::new(p);
    car.start().unwrap();
    let o = car.outputs();
    for i in 0..CORNERS {
        assert!(
            (o.y[i] - o.road[i]).abs() < 1e-12,
            "wheel {} is {} m off the road",
            i + 1,
            o.y[i] - o.road[i]
        );
        assert!(
            o.defl[i].abs() < 1e-12,
            "spring {} deflects {} m",
            i + 1,
            o.defl[i]
        );
    }
    assert!(
        o.road[0] != o.road[2],
        "the front and the rear axle stand at different heights"
    );
}

#[test]
fn an_actuator_force_at_the_start_is_carried_by_the_springs_already() {
    let mut car = rough(3, 10.0);
    car.inputs.force = [400.0, -300.0, 200.0, 100.0];
    car.start().unwrap();
    for (i, acc) in static_accelerations(&car).into_iter().enumerate() {
        assert!(acc.abs() < 1e-9, "static acceleration {i} is {acc} m/s2");
    }
}

/// An FMU in initialization mode from `start` s, the Reals named set.
fn initialising(start: f64, reals: &[(&str, f64)]) -> Slave<Fmu> {
    let mut s = Slave::<Fmu>::new(true).unwrap();
    s.setup_experiment(start, None).unwrap();
    s.enter_initialization_mode().unwrap();
    for (name, value) in reals {
        s.set_real(&[vr(name)], &[*value]).unwrap();
    }
    s
}

#[test]
fn exit_initialization_puts_the_fmu_on_the_road_unless_it_is_to_be_dropped() {
    // The default, on the paper's sine road: the rear axle, a wheelbase
    // behind, starts on it 0.6 mm up.
    let mut s = initialising(0.0, &[]);
    s.exit_initialization_mode().unwrap();
    let o = *s.model().outputs();
    assert!(
        o.road[2].abs() > 1e-4,
        "the rear axle's road is {} m",
        o.road[2]
    );
    for i in 0..CORNERS {
        assert!(
            (o.y[i] - o.road[i]).abs() < 1e-12,
            "wheel {} on the road",
            i + 1
        );
    }
    // Dropped, as the paper's runs start.
    let mut s = initialising(0.0, &[]);
    s.set_boolean(&[vr("start_on_road")], &[false]).unwrap();
    s.exit_initialization_mode().unwrap();
    assert_eq!(s.model().car.state, [0.0; 14]);
}

#[test]
fn a_car_with_no_equilibrium_is_refused_at_exit_initialization_and_can_be_fixed() {
    // The right-hand springs alone stand in one line: nothing holds the roll.
    let springs = [("k1", 0.0), ("kn1", 0.0), ("k3", 0.0), ("kn3", 0.0)];
    // From 5 s, so that a start, which puts the car 50 m along, shows.
    let mut s = initialising(5.0, &springs);
    s.set_boolean(&[vr("start_on_road")], &[true]).unwrap();
    let before = s.model().car.clone();
    match s.exit_initialization_mode() {
        Err(Fail::Refused(why)) => assert!(why.contains("no static equilibrium"), "{why}"),
        other => panic!("expected a refusal, got {other:?}"),
    }
    assert_eq!(s.model().car, before, "a refused start changes nothing");
    s.set_real(&[vr("k3")], &[17_000.0]).unwrap();
    s.exit_initialization_mode().unwrap();
}

/// The r.m.s. over the first 0.5 s of the difference of two runs'
/// accelerations (wheels and body corners), over the r.m.s. of the
/// reference's over 10 s; the largest of the eight.
fn departure(out: &[Outputs], reference: &[Outputs]) -> f64 {
    let signals: [fn(&Outputs, usize) -> f64; 2] = [|o, i| o.acc_wheel[i], |o, i| o.acc_corner[i]];
    let mut worst: f64 = 0.0;
    for signal in signals {
        for i in 0..CORNERS {
            let apart = rms(out[..50]
                .iter()
                .zip(reference)
                .map(|(a, b)| signal(a, i) - signal(b, i)));
            let scale = rms(reference[..1000].iter().map(|o| signal(o, i)));
            worst = worst.max(apart / scale);
        }
    }
    worst
}

#[test]
fn a_run_in_starts_the_car_as_one_that_has_driven_the_road() {
    let mut sine = Car::default();
    sine.params.start_on_road = true;
    let cars = [
        ("the sine road", sine),
        ("class C", rough(3, 10.0)),
        ("class C at 25 m/s", rough(3, 25.0)),
    ];
    for (road, car) in cars {
        let started = |run_in: f64| {
            let mut car = car.clone();
            car.params.run_in = run_in;
            car.start().unwrap();
            assert_eq!(car.time, 0.0);
            drive(&mut car, 10.1)
        };
        // Thirty seconds of road: what is left of the start is e^-75 of it.
        let driving = started(30.0);
        let (at_rest, run_in) = (started(0.0), started(5.0));
        let (rest, five) = (departure(&at_rest, &driving), departure(&run_in, &driving));
        eprintln!(
            "{road}: first 0.5 s apart from a driving car by {rest:.3} at rest, {five:.1e} after a 5 s run-in"
        );
        assert!(rest > 0.1, "{road}: at rest is already driving ({rest})");
        assert!(
            five < 1e-3,
            "{road}: a 5 s run-in leaves {five} of the start"
        );
        assert!(kick(&run_in) <= 3.0, "{road}: {:.2}", kick(&run_in));
    }
}

#[test]
fn a_run_in_longer_than_one_calls_solver_steps_is_refused() {
    let mut car = Car::default();
    car.params.run_in = 201.0;
    let why = car.validate().unwrap_err();
    assert!(
        why.contains("run_in must be within 0..200 s, 200000 solver steps"),
        "{why}"
    );
}
