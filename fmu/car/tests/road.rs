//! ISO 8608 roughness and the driver's seat: the generated road has the
//! standard's spectrum, is fixed by its seed, and reaches all four wheels,
//! the rear ones (a + b) / V after the front.

#![forbid(unsafe_code)]

use realfft::RealFftPlanner;
use suspension::model::{Car, Params};
use suspension::roughness::{BAND, LENGTH, N0, Surface, class_gd0, psd};

/// Spatial sampling of the tracks in these tests, m.
const DS: f64 = 0.05;

/// One-sided Welch PSD (Hann) of a periodic record, with segments that wrap
/// around and start every `hop` samples. On a sum of lines k / LENGTH, the
/// cross terms of two lines cancel over the segment starts unless the lines
/// lie a multiple of x.len() / hop apart; a hop of 1/16 of a 512 m segment
/// puts those pairs 16 bins apart, far outside the window's main lobe, so
/// the estimate hardly scatters. Returns (n, Gd).
fn welch(x: &[f64], segment: usize, hop: usize) -> Vec<(f64, f64)> {
    let mut planner = RealFftPlanner::<f64>::new();
    let fft = planner.plan_fft_forward(segment);
    let window: Vec<f64> = (0..segment)
        .map(|i| 0.5 - 0.5 * (2.0 * std::f64::consts::PI * i as f64 / segment as f64).cos())
        .collect();
    let power: f64 = window.iter().map(|w| w * w).sum();
    let count = x.len() / hop;
    let mut sum = vec![0.0; segment / 2 + 1];
    let mut buffer = fft.make_input_vec();
    let mut spectrum = fft.make_output_vec();
    for s in 0..count {
        for (i, b) in buffer.iter_mut().enumerate() {
            *b = x[(s * hop + i) % x.len()] * window[i];
        }
        fft.process(&mut buffer, &mut spectrum).unwrap();
        for (acc, c) in sum.iter_mut().zip(&spectrum) {
            *acc += c.norm_sqr();
        }
    }
    let df = 1.0 / (segment as f64 * DS);
    sum.iter()
        .enumerate()
        .skip(1)
        .map(|(k, p)| (k as f64 * df, 2.0 * p * DS / (power * count as f64)))
        .collect()
}

fn track(surface: &Surface, side: usize) -> Vec<f64> {
    let n = (LENGTH / DS).round() as usize;
    (0..n).map(|i| surface.at(i as f64 * DS)[side]).collect()
}

/// Welch bins whose window main lobe (two bins either side) lies inside the
/// band: nearer the edges a bin averages the band with the empty outside.
fn in_band(estimate: &[(f64, f64)]) -> impl Iterator<Item = &(f64, f64)> {
    let df = estimate[0].0;
    estimate
        .iter()
        .filter(move |(n, _)| *n - 2.0 * df >= BAND.0 && *n + 2.0 * df <= BAND.1)
}

/// Gd(n0) of an estimate as ISO 8608 fits it with the waviness fixed at 2:
/// the geometric mean of Gd(n) (n / n0)^2 over the band.
fn fitted_gd0(estimate: &[(f64, f64)]) -> f64 {
    let logs: Vec<f64> = in_band(estimate)
        .map(|(n, g)| (g * (n / N0).powi(2)).ln())
        .collect();
    (logs.iter().sum::<f64>() / logs.len() as f64).exp()
}

#[test]
fn classes_a_and_c_have_the_iso_8608_spectrum() {
    for class in [1, 3] {
        let gd0 = class_gd0(class).unwrap();
        let mut fits = Vec::new();
        for seed in 0..8 {
            let surface = Surface::new(gd0, seed);
            for side in 0..2 {
                // 512 m segments every 32 m: 0.002 cycles/m bins centred
                // from 0.0156 to 2.82 cycles/m, whose main lobes together
                // span the band.
                let estimate = welch(&track(&surface, side), 10240, 640);
                let mut worst: f64 = 0.0;
                for &(n, g) in in_band(&estimate) {
                    worst = worst.max((g / psd(gd0, n) - 1.0).abs());
                }
                // ISO 8608 classes are a factor of 4 apart in Gd(n0); 5 % per
                // bin is what the dense overlap leaves: the window's bias on
                // the n^-2 curve (1.6 % at the lowest bin) and the scatter.
                assert!(
                    worst < 0.05,
                    "class {class}, seed {seed}, side {side}: a Welch bin is {:.1} % off Gd(n)",
                    100.0 * worst
                );
                fits.push(fitted_gd0(&estimate));
            }
        }
        let mean = fits.iter().sum::<f64>() / fits.len() as f64;
        assert!(
            (mean / gd0 - 1.0).abs() < 0.01,
            "class {class}: mean fitted Gd(n0) {mean:e} against {gd0:e}"
        );
    }
}

#[test]
fn every_line_of_the_band_has_its_amplitude() {
    // Over exactly one period, a rectangular-window periodogram has one bin
    // per line: the lowest lines of the band, below Welch's reach, too.
    let gd0 = class_gd0(1).unwrap();
    let x = track(&Surface::new(gd0, 3), 0);
    let mut planner = RealFftPlanner::<f64>::new();
    let fft = planner.plan_fft_forward(x.len());
    let mut input = x.clone();
    let mut spectrum = fft.make_output_vec();
    fft.process(&mut input, &mut spectrum).unwrap();
    let dn = 1.0 / LENGTH;
    let scale = 2.0 * DS / x.len() as f64;
    let mut lines = 0;
    for (k, c) in spectrum.iter().enumerate().skip(1).take(4000) {
        let n = k as f64 * dn;
        let g = scale * c.norm_sqr();
        if n >= BAND.0 && n <= BAND.1 {
            lines += 1;
            assert!((g / psd(gd0, n) - 1.0).abs() < 1e-3, "line at {n}: {g:e}");
        } else {
            assert!(g < 1e-9 * psd(gd0, BAND.1), "no line at {n}: {g:e}");
        }
    }
    assert_eq!(lines, 2886, "k / 1024 cycles/m for k = 12..=2897");
}

#[test]
fn a_seed_fixes_the_road_and_the_tracks_are_independent() {
    let gd0 = class_gd0(3).unwrap();
    let a = Surface::new(gd0, 42);
    let left = track(&a, 0);
    assert_eq!(
        left,
        track(&Surface::new(gd0, 42), 0),
        "same seed, same road"
    );
    assert_ne!(
        left,
        track(&Surface::new(gd0, 43), 0),
        "another seed, another road"
    );
    // The n^-2 spectrum puts most of the variance in a few long waves, so
    // two independent tracks' heights may correlate by chance; their
    // increments, nearly white, may not.
    let diff = |x: &[f64]| x.windows(2).map(|w| w[1] - w[0]).collect::<Vec<_>>();
    let (dl, dr) = (diff(&left), diff(&track(&a, 1)));
    let dot = |x: &[f64], y: &[f64]| x.iter().zip(y).map(|(a, b)| a * b).sum::<f64>();
    let rho = dot(&dl, &dr) / (dot(&dl, &dl) * dot(&dr, &dr)).sqrt();
    assert!(rho.abs() < 0.05, "left and right correlate: {rho}");
    let threads: Vec<Vec<f64>> = std::thread::scope(|s| {
        let handles: Vec<_> = (0..2)
            .map(|_| s.spawn(|| track(&Surface::new(gd0, 42), 0)))
            .collect();
        handles.into_iter().map(|h| h.join().unwrap()).collect()
    });
    assert!(threads.iter().all(|t| *t == left), "any thread, same road");
}

#[test]
fn the_rear_wheels_follow_the_front_track_and_the_sides_differ() {
    let mut p = Params::default();
    p.road.class = 3;
    p.road.seed = 5;
    p.road.amplitude = 0.0;
    let mut car = Car::new(p);
    // (a + b) / V = 0.26 s, an exact number of 0.01 s steps.
    let lag = ((car.params.wheelbase() / car.travel.speed) / 0.01).round() as usize;
    let mut roads = vec![car.outputs().road];
    for _ in 0..1000 {
        car.advance(0.01).unwrap();
        roads.push(car.outputs().road);
    }
    for i in 0..roads.len() - lag {
        let (front, rear) = (roads[i], roads[i + lag]);
        assert!((rear[2] - front[0]).abs() < 1e-12, "rear left at step {i}");
        assert!((rear[3] - front[1]).abs() < 1e-12, "rear right at step {i}");
    }
    assert_eq!(roads[0][0], 0.0, "the track starts at the car's rest level");
    let apart = roads.iter().filter(|r| (r[0] - r[1]).abs() > 1e-3).count();
    assert!(apart > 100, "left and right tracks must differ");
    assert!(
        car.state.iter().any(|v| v.abs() > 1e-4),
        "the roughness must move the car"
    );
}

#[test]
fn roughness_adds_to_the_sine_and_the_step() {
    let mut smooth = Params::default();
    smooth.road.step_height = 0.01;
    smooth.road.step_time = 3.0;
    let mut rough = smooth.clone();
    rough.road.gd0 = 1e-4;
    rough.road.seed = 9;
    let surface = Surface::new(1e-4, 9);
    let (mut a, mut b) = (Car::new(smooth), Car::new(rough));
    for i in 1..=500 {
        a.advance(0.01).unwrap();
        b.advance(0.01).unwrap();
        let t = i as f64 * 0.01;
        let (ra, rb) = (a.outputs().road, b.outputs().road);
        let [l, r] = surface.at(10.0 * t);
        assert!((rb[0] - ra[0] - l).abs() < 1e-12 && (rb[1] - ra[1] - r).abs() < 1e-12);
    }
}

#[test]
fn road_class_and_gd0_are_checked() {
    let mut p = Params::default();
    p.road.class = 9;
    assert!(p.validate().unwrap_err().contains("road_class"));
    p.road.class = 2;
    p.road.gd0 = 1e-4;
    assert!(p.validate().unwrap_err().contains("not both"));
    p.road.class = 0;
    p.road.gd0 = -1e-4;
    assert!(p.validate().unwrap_err().contains("road_gd0"));
    p.road.gd0 = 1e-4;
    assert!(p.validate().is_ok());
}

#[test]
fn the_seat_moves_as_the_rigid_body_at_its_place() {
    let mut p = Params::default();
    p.road.class = 3;
    let mut car = Car::new(p.clone());
    for _ in 0..300 {
        car.advance(0.01).unwrap();
        // Over the front-left wheel, the seat sees that corner; at the
        // centre of gravity, the heave.
        car.params.seat_x = car.params.a;
        car.params.seat_y = car.params.c;
        let out = car.outputs();
        assert!((out.acc_seat - out.acc_corner[0]).abs() < 1e-12);
        car.params.seat_x = -car.params.b;
        car.params.seat_y = -car.params.d;
        let out = car.outputs();
        assert!((out.acc_seat - out.acc_corner[3]).abs() < 1e-12);
        car.params.seat_x = 0.0;
        car.params.seat_y = 0.0;
        assert_eq!(car.outputs().acc_seat, car.outputs().acc_body);
    }
    let driver = Car::new(p).params;
    assert_eq!((driver.seat_x, driver.seat_y), (0.3, 0.35));
}
