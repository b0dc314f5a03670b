//! A 40 s run at 100 Hz (4000 communication steps, acc_corner1 read after
//! each), natively and through the bundled FMU's C API via the `fmi`
//! importer, and natively on an ISO 8608 class C road (roughness synthesis
//! included). Real-time factor = 40 s / the time per run.

#![forbid(unsafe_code)]

use criterion::{Criterion, criterion_group, criterion_main};
use fmi::fmi2::import::Fmi2Import;
use fmi::fmi2::instance::{CoSimulation, Common};
use fmi::traits::FmiImport;
use suspension::model::{Car, Params};

const H: f64 = 0.01;
const STEPS: usize = 4000;

fn native() -> f64 {
    native_on(0)
}

fn native_on(road_class: i32) -> f64 {
    let mut params = Params::default();
    params.fault.reduction = 0.5;
    params.road.class = road_class;
    let mut car = Car::new(params);
    car.start().unwrap();
    let mut sum = 0.0;
    for _ in 0..STEPS {
        car.advance(H).unwrap();
        sum += car.outputs().acc_corner[0];
    }
    sum
}

fn through_fmu(import: &Fmi2Import, vrs: [u32; 2]) -> f64 {
    let mut fmu = import.instantiate_cs("bench", false, false).unwrap();
    fmu.set_real(&[vrs[0]], &[0.5]).unwrap();
    fmu.setup_experiment(None, 0.0, None).unwrap();
    fmu.enter_initialization_mode().unwrap();
    fmu.exit_initialization_mode().unwrap();
    let mut sum = 0.0;
    let mut value = [0.0];
    for i in 0..STEPS {
        fmu.do_step(i as f64 * H, H, true).unwrap();
        fmu.get_real(&[vrs[1]], &mut value).unwrap();
        sum += value[0];
    }
    sum
}

fn realtime(c: &mut Criterion) {
    let import: Fmi2Import = fmi::import::from_path(interop::fmu_path()).unwrap();
    let vr = |name: &str| {
        import
            .model_description()
            .model_variable_by_name(name)
            .unwrap()
            .value_reference
    };
    let vrs = [vr("fault_reduction"), vr("acc_corner1")];
    assert_eq!(
        native(),
        through_fmu(&import, vrs),
        "both paths compute the same run"
    );
    ratio(&import, vrs);
    let mut group = c.benchmark_group("40 s run at 100 Hz");
    group.sample_size(30);
    group.bench_function("native", |b| b.iter(native));
    group.bench_function("FMU C API", |b| b.iter(|| through_fmu(&import, vrs)));
    group.bench_function("native, class C road", |b| b.iter(|| native_on(3)));
    group.finish();
}

/// The FMU's time per run against the native model's, from runs taken in
/// turn (so that both see the same machine), printed as a median ratio.
fn ratio(import: &Fmi2Import, vrs: [u32; 2]) {
    let time = |f: &dyn Fn() -> f64| {
        let start = std::time::Instant::now();
        std::hint::black_box(f());
        start.elapsed().as_secs_f64()
    };
    let mut ratios: Vec<f64> = (0..60)
        .map(|_| time(&|| through_fmu(import, vrs)) / time(&native))
        .collect();
    ratios.sort_by(f64::total_cmp);
    println!(
        "FMU C API / native, median of 60 pairs of 40 s runs: {:.3} (quartiles {:.3}-{:.3})",
        ratios[30], ratios[15], ratios[45]
    );
}

criterion_group!(benches, realtime);
criterion_main!(benches);
