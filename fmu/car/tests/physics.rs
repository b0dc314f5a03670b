//! Tests that would catch wrong physics in the full-car model.

#![forbid(unsafe_code)]

use nalgebra::{DMatrix, DVector, SymmetricEigen};
use suspension::model::{Car, Component, DOF, Params};

/// Runs `car` for `duration` at communication step `h`, recording outputs.
fn run(car: &mut Car, duration: f64, h: f64) -> Vec<suspension::model::Outputs> {
    let n = (duration / h).round() as usize;
    let mut out = vec![car.outputs()];
    for _ in 0..n {
        car.advance(h).expect("finite");
        out.push(car.outputs());
    }
    out
}

fn flat_road() -> Params {
    let mut p = Params::default();
    p.road.amplitude = 0.0;
    p.road.step_height = 0.0;
    p
}

#[test]
fn zero_input_stays_at_rest() {
    let mut car = Car::new(flat_road());
    car.params.fault.reduction = 0.7;
    run(&mut car, 40.0, 0.01);
    assert_eq!(car.state, [0.0; 14], "no road, no force: nothing may move");
    assert_eq!(car.outputs().acc_corner, [0.0; 4]);
}

#[test]
fn an_actuator_force_stretches_each_spring_by_its_own_static_deflection() {
    // At rest with the same force F at every corner, each spring carries F
    // (k d + kn d^3 = F, the damper idle) and the tyres carry what they did:
    // the wheels stay where they were and the body rises on the springs.
    let force = 500.0;
    let mut car = Car::new(flat_road());
    car.inputs.force = [force; 4];
    let out = run(&mut car, 30.0, 0.01);
    let last = out.last().unwrap();
    for i in 0..4 {
        let (k, kn) = (car.params.k[i], car.params.kn[i]);
        // Newton on k d + kn d^3 - F from the linear guess F / k.
        let mut d = force / k;
        for _ in 0..20 {
            d -= (k * d + kn * d * d * d - force) / (k + 3.0 * kn * d * d);
        }
        assert!(
            (last.defl[i] - d).abs() < 1e-6 * d,
            "corner {}: deflection {} m, static {d} m",
            i + 1,
            last.defl[i]
        );
        assert!(
            last.y[i].abs() < 1e-9 * d,
            "wheel {} moved: {}",
            i + 1,
            last.y[i]
        );
    }
    assert!(last.z > 0.0, "an upward force on the body lifts it");
}

#[test]
fn symmetric_road_and_car_gives_zero_roll() {
    // Table 1's car is not left/right symmetric (c = 0.7, d = 0.8), so heave
    // rolls it; with c = d the same road on both sides must give no roll.
    let mut p = Params {
        c: 0.75,
        d: 0.75,
        ..Params::default()
    };
    p.road.step_height = 0.01;
    p.road.step_time = 5.0;
    let mut car = Car::new(p);
    let out = run(&mut car, 10.0, 0.01);
    assert!(
        out.iter().all(|o| o.phi == 0.0),
        "roll must stay exactly zero"
    );
    assert!(out.iter().any(|o| o.z.abs() > 1e-3), "the car must move");

    let mut lopsided = Car::new(Params {
        road: car.params.road.clone(),
        ..Params::default()
    });
    let out = run(&mut lopsided, 10.0, 0.01);
    assert!(
        out.iter().any(|o| o.phi.abs() > 1e-5),
        "with c != d heave couples into roll"
    );
}

/// Mass and stiffness matrices of the undamped model linearised about rest,
/// derived here independently from Eq. 1-9: q = (z, theta, phi, y1..y4),
/// deflection D_i = z + x_i theta + l_i phi - y_i.
fn linear_model(p: &Params) -> (DVector<f64>, DMatrix<f64>) {
    let mass = DVector::from_vec(vec![
        p.body_mass,
        p.pitch_inertia,
        p.roll_inertia,
        p.wheel_mass[0],
        p.wheel_mass[1],
        p.wheel_mass[2],
        p.wheel_mass[3],
    ]);
    let (x, l) = (p.lever_x(), p.lever_l());
    let mut k = DMatrix::zeros(DOF, DOF);
    for i in 0..4 {
        let mut g = DVector::zeros(DOF);
        g[0] = 1.0;
        g[1] = x[i];
        g[2] = l[i];
        g[3 + i] = -1.0;
        k += p.k[i] * &g * g.transpose();
        k[(3 + i, 3 + i)] += p.kt[i];
    }
    (mass, k)
}

#[test]
fn free_response_has_the_natural_frequencies_of_the_linearised_model() {
    let mut p = flat_road();
    p.be = [0.0; 4];
    p.bc = [0.0; 4];
    let (mass, k) = linear_model(&p);
    // Mass-normalised: A = M^-1/2 K M^-1/2, eigenvalues omega^2.
    let inv_sqrt = mass.map(|m| 1.0 / m.sqrt());
    let a = DMatrix::from_fn(DOF, DOF, |r, c| inv_sqrt[r] * k[(r, c)] * inv_sqrt[c]);
    let eig = SymmetricEigen::new(a);
    for mode in 0..DOF {
        let omega = eig.eigenvalues[mode].sqrt();
        let shape = eig.eigenvectors.column(mode).component_mul(&inv_sqrt);
        let shape = &shape / shape.amax();
        // Start displaced 0.1 mm along the mode shape; it must oscillate
        // alone at its own frequency.
        let mut car = Car::new(p.clone());
        for j in 0..DOF {
            car.state[j] = 1e-4 * shape[j];
        }
        let h = 1e-3;
        let cycles = 20.0;
        let duration = cycles * 2.0 * std::f64::consts::PI / omega;
        let project = |s: &[f64; 14]| (0..DOF).map(|j| s[j] * shape[j] * mass[j]).sum::<f64>();
        let mut crossings = Vec::new();
        let (mut t, mut prev) = (0.0, project(&car.state));
        while t < duration {
            car.advance(h).unwrap();
            t += h;
            let now = project(&car.state);
            if prev.signum() != now.signum() && now != 0.0 {
                crossings.push(t - h * now / (now - prev));
            }
            prev = now;
        }
        let periods = (crossings.len() - 1) as f64 / 2.0;
        let measured =
            2.0 * std::f64::consts::PI * periods / (crossings.last().unwrap() - crossings[0]);
        let f = omega / (2.0 * std::f64::consts::PI);
        assert!(
            (measured / omega - 1.0).abs() < 2e-3,
            "mode {mode}: linear model {f:.4} Hz, simulated {:.4} Hz",
            measured / (2.0 * std::f64::consts::PI)
        );
    }
}

#[test]
fn halving_the_communication_step_changes_nothing_beyond_solver_error() {
    let mut p = Params::default();
    p.fault.reduction = 0.5;
    p.road.step_height = 0.01;
    let coarse = run(&mut Car::new(p.clone()), 40.0, 0.01);
    let fine = run(&mut Car::new(p.clone()), 40.0, 0.005);
    let scale = coarse
        .iter()
        .map(|o| o.acc_corner[0].abs())
        .fold(0.0, f64::max);
    let worst = coarse
        .iter()
        .zip(fine.iter().step_by(2))
        .map(|(a, b)| (a.acc_corner[0] - b.acc_corner[0]).abs())
        .fold(0.0, f64::max);
    assert!(
        worst <= 1e-9 * scale,
        "same substep grid: only rounding may differ ({worst})"
    );

    // A step that is no multiple of the solver step leaves a shorter last
    // substep: now the solver's own error shows, and it must be small.
    let odd = run(&mut Car::new(p), 40.0, 0.0125);
    // Common instants every 0.05 s.
    let worst = odd
        .iter()
        .step_by(4)
        .zip(coarse.iter().step_by(5))
        .map(|(a, b)| (a.acc_corner[0] - b.acc_corner[0]).abs())
        .fold(0.0, f64::max);
    assert!(
        worst <= 1e-4 * scale,
        "solver error {worst} against signal {scale}"
    );
}

#[test]
fn the_fault_takes_effect_exactly_at_fault_time() {
    let healthy = Params::default();
    let mut faulty = Params::default();
    faulty.fault.reduction = 0.6;
    let a = run(&mut Car::new(healthy), 21.0, 0.01);
    let b = run(&mut Car::new(faulty), 21.0, 0.01);
    let at = 2000; // t = 20 s
    assert!(
        a[..at].iter().zip(&b[..at]).all(|(a, b)| a == b),
        "identical before the fault"
    );
    assert_eq!(a[at].z, b[at].z, "the state is continuous at the fault");
    assert_ne!(
        a[at].acc_corner[0], b[at].acc_corner[0],
        "the force changes at t = fault_time"
    );
}

#[test]
fn substeps_end_exactly_at_time_events() {
    // An event between grid points: if a substep straddled it, the error
    // would shrink only linearly with the step; hitting it keeps RK4's
    // fourth order (error / 16 per halving).
    let mut p = Params::default();
    p.fault.reduction = 0.9;
    p.fault.time = 20.000_37;
    p.road.step_height = 0.01;
    p.road.step_time = 20.000_61;
    let at = |dt: f64| {
        let mut car = Car::new(Params {
            solver_step: dt,
            ..p.clone()
        });
        car.advance(20.0).unwrap();
        car.advance(0.5).unwrap();
        car.state
    };
    let (s1, s2, s3) = (at(4e-3), at(2e-3), at(1e-3));
    let e12 = (s1[10] - s2[10]).abs();
    let e23 = (s2[10] - s3[10]).abs();
    assert!(
        e12 / e23 > 10.0,
        "convergence ratio {} (fourth order gives 16)",
        e12 / e23
    );
}

#[test]
fn a_diverging_state_is_an_error_not_a_number() {
    // Far past RK4's stability limit for the wheel hop.
    let p = Params {
        solver_step: 0.5,
        ..Params::default()
    };
    let mut car = Car::new(p);
    let err = (0..1000).find_map(|_| car.advance(0.5).err());
    assert!(err.is_some(), "the integration must report the blow-up");
}

#[test]
fn a_variable_communication_step_gives_the_fixed_step_result() {
    let mut p = Params::default();
    p.fault.reduction = 0.5;
    let fixed = run(&mut Car::new(p.clone()), 30.0, 0.01);
    let mut car = Car::new(p);
    let scale = fixed
        .iter()
        .map(|o| o.acc_corner[0].abs())
        .fold(0.0, f64::max);
    for reference in &fixed[1..] {
        car.advance(0.0035).unwrap();
        car.advance(0.0065).unwrap();
        let err = (car.outputs().acc_corner[0] - reference.acc_corner[0]).abs();
        assert!(err <= 1e-4 * scale, "at t = {}: {err}", car.time);
    }
}

/// The wheel accelerations at rest on a flat road but for one wheel moving
/// down at 0.1 m/s at `corner`, with `fault` of `reduction` there from t = 0.
fn wheel_accelerations(corner: usize, component: Component, reduction: f64) -> [f64; 4] {
    let mut p = flat_road();
    p.fault.corner = corner;
    p.fault.component = component;
    p.fault.reduction = reduction;
    p.fault.time = 0.0;
    let mut car = Car::new(p);
    // Deflection rate +0.1 m/s: the damper extends, at be.
    car.state[DOF + 3 + corner] = -0.1;
    car.outputs().acc_wheel
}

#[test]
fn a_damper_fault_scales_that_corners_damping_alone() {
    let p = Params::default();
    for corner in 0..4 {
        let m = p.wheel_mass[corner];
        let healthy = wheel_accelerations(corner, Component::Damper, 0.0);
        let weak = wheel_accelerations(corner, Component::Damper, 0.4);
        // The wheel feels only its damper: spring and tyre are at rest.
        assert!(
            (healthy[corner] - p.be[corner] * 0.1 / m).abs() < 1e-9,
            "{healthy:?}"
        );
        assert!(
            (weak[corner] - 0.6 * p.be[corner] * 0.1 / m).abs() < 1e-9,
            "{weak:?}"
        );
        // A spring fault leaves the damping alone.
        let spring = wheel_accelerations(corner, Component::Spring, 0.4);
        assert_eq!(spring[corner], healthy[corner]);
    }
    // In compression the damper works at bc, scaled alike.
    let mut p = flat_road();
    p.fault = suspension::model::Fault {
        corner: 2,
        component: Component::Damper,
        reduction: 1.0,
        time: 0.0,
    };
    let mut car = Car::new(p);
    car.state[DOF + 3 + 2] = 0.1;
    assert_eq!(
        car.outputs().acc_wheel[2],
        0.0,
        "a damper that is gone damps nothing"
    );
}

#[test]
fn a_tyre_fault_scales_that_corners_tyre_alone() {
    for corner in 0..4 {
        let wheel_acceleration = |component: Component, reduction: f64| {
            let mut p = flat_road();
            p.fault = suspension::model::Fault {
                corner,
                component,
                reduction,
                time: 0.0,
            };
            let mut car = Car::new(p);
            // The road rises 1 cm under every wheel; body and wheels at rest,
            // so only the tyres push.
            car.inputs.road_ext = [0.01; 4];
            car.outputs().acc_wheel
        };
        let p = Params::default();
        let healthy = wheel_acceleration(Component::Tyre, 0.0);
        let soft = wheel_acceleration(Component::Tyre, 0.4);
        for i in 0..4 {
            let tyre = p.kt[i] * 0.01 / p.wheel_mass[i];
            assert!((healthy[i] - tyre).abs() < 1e-9, "{healthy:?}");
            let expected = if i == corner { 0.6 * tyre } else { tyre };
            assert!(
                (soft[i] - expected).abs() < 1e-9,
                "corner {corner}: {soft:?}"
            );
        }
        // Spring and damper faults leave the tyre alone.
        for component in [Component::Spring, Component::Damper] {
            assert_eq!(wheel_acceleration(component, 0.4), healthy);
        }
    }
}

#[test]
fn the_rear_wheels_meet_the_step_where_the_front_ones_did_at_any_speed() {
    let mut p = flat_road();
    p.road.step_height = 0.01;
    p.road.step_time = 1.0;
    let mut car = Car::new(p);
    let wheelbase = car.params.wheelbase();
    // 10 m/s to the step, then 4 m/s: the rear wheels get there after
    // the 10 m/s's 0.26 s, at (2.6 - 10 * 0.1) / 4 = 0.4 s after the change.
    let (mut front_step, mut rear_step) = (None, None);
    let h = 0.001;
    for n in 1..=3000 {
        if n == 1101 {
            car.set_speed(4.0);
        }
        car.advance(h).expect("finite");
        let road = car.outputs().road;
        if front_step.is_none() && road[0] != 0.0 {
            front_step = Some(car.travel.front(car.time));
        }
        if rear_step.is_none() && road[2] != 0.0 {
            rear_step = Some((car.time, car.travel.rear(car.time, wheelbase)));
        }
    }
    let front_step = front_step.expect("the front wheels reach the step");
    let (time, rear_step) = rear_step.expect("the rear wheels reach the step");
    assert!((front_step - 10.0).abs() < 1e-9, "{front_step}");
    assert!((rear_step - front_step).abs() < 1e-9, "{rear_step}");
    assert!((time - 1.5).abs() < 1e-9, "{time}");
}

#[test]
fn at_a_changing_speed_the_road_is_the_one_at_the_distance_travelled() {
    let mut p = Params::default();
    p.road.class = 3;
    p.road.seed = 7;
    let wheelbase = p.wheelbase();
    let mut ramp = Car::new(p.clone());
    // The same road profile read at 1 m/s: at time s the car is at s metres.
    let mut crawl = Car::new(p);
    crawl.set_speed(1.0);
    let (h, mut front) = (0.01, 0.0);
    for n in 0..6000 {
        let speed = 8.0 + 17.0 * n as f64 / 6000.0;
        ramp.set_speed(speed);
        ramp.advance(h).expect("finite");
        front += speed * h;
        let rear = front - wheelbase;
        let road = ramp.outputs().road;
        crawl.time = front;
        let ahead = crawl.outputs().road;
        crawl.time = rear + wheelbase;
        let behind = crawl.outputs().road;
        for i in 0..2 {
            assert!((road[i] - ahead[i]).abs() < 1e-9, "front at {front} m");
            assert!(
                (road[2 + i] - behind[2 + i]).abs() < 1e-9,
                "rear at {rear} m"
            );
        }
    }
    // 8 -> 25 m/s over a minute: about 990 m.
    assert!((front - 990.0).abs() < 1.0, "{front}");
}
