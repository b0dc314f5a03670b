//! The classifier's training at the paper's size: 15 features, the 20-10
//! network, 4 classes and 1200 windows, 100 L-BFGS iterations from one
//! start. Nearly all of it is backpropagation, which the paper run's
//! refit spends most of its time in.

use criterion::{Criterion, criterion_group, criterion_main};
use diagnostics::kernel::ml::MlpParams;
use nalgebra::DMatrix;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, StandardNormal};

fn windows() -> (DMatrix<f64>, Vec<usize>) {
    let mut rng = ChaCha8Rng::seed_from_u64(1);
    let (n, features, classes) = (1200, 15, 4);
    let y: Vec<usize> = (0..n).map(|i| i % classes).collect();
    let x = DMatrix::from_fn(n, features, |r, c| {
        let noise: f64 = StandardNormal.sample(&mut rng);
        ((y[r] * (c + 1)) % 5) as f64 * 0.4 + noise
    });
    (x, y)
}

fn training(c: &mut Criterion) {
    let (x, y) = windows();
    let params = MlpParams {
        starts: 1,
        max_iter: 100,
        ..MlpParams::default()
    };
    let mut group = c.benchmark_group("network");
    group.sample_size(20);
    group.bench_function("100 L-BFGS iterations, 1200 x 15", |b| {
        b.iter(|| params.fit(&x, &y, 4).unwrap())
    });
    group.finish();
}

criterion_group!(benches, training);
criterion_main!(benches);
