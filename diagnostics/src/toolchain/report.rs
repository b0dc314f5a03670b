//! The tool-chain study as markdown: the ride with and without the
//! controller, and the diagnosis with the controller in the loop.

use std::fmt::Write;

use crate::kernel::markdown::pct;
use crate::paper::study::Judgement;
use crate::toolchain::study::{PASSIVE, ToolchainReport};

pub fn markdown(r: &ToolchainReport) -> String {
    [ride(r), verdicts(r)].concat()
}

pub fn ride(r: &ToolchainReport) -> String {
    let p = &r.ride_params;
    let mut s = String::new();
    let _ = writeln!(s, "# The car in a tool chain\n");
    let _ = writeln!(
        s,
        "The systems `{}` (road FMU and car) and `{}` (road, car and skyhook controller), from their SSP archives, run by the project's master: {} s at {} s steps, judged from {} s on. Class C (ISO 8608) road.\n",
        r.passive, r.closed_loop, p.stop_time, p.step, p.from
    );
    let _ = writeln!(s, "## Ride\n");
    let _ = writeln!(
        s,
        "| speed | system | a_w at the seat (m/s²) | r.m.s. dynamic tyre load (N) | r.m.s. suspension travel (mm) |\n|---|---|---|---|---|"
    );
    for row in &r.ride {
        let passive = r
            .ride
            .iter()
            .find(|p| p.system == PASSIVE && p.speed == row.speed);
        let change = |now: f64, before: Option<f64>| match before {
            Some(b) if row.system != PASSIVE && b != 0.0 => {
                format!(" ({:+.0} %)", 100.0 * (now / b - 1.0))
            }
            _ => String::new(),
        };
        let _ = writeln!(
            s,
            "| {} m/s | {} | {:.3}{} | {:.0}{} | {:.2}{} |",
            row.speed,
            row.system,
            row.a_w,
            change(row.a_w, passive.map(|p| p.a_w)),
            row.tyre_load_rms,
            change(row.tyre_load_rms, passive.map(|p| p.tyre_load_rms)),
            1e3 * row.travel_rms,
            change(row.travel_rms, passive.map(|p| p.travel_rms)),
        );
    }
    s.push('\n');
    s
}

fn cell(j: &Judgement) -> String {
    let unknown = if j.outlier {
        format!(", unknown ({}/{})", j.outlier_windows, j.windows)
    } else {
        String::new()
    };
    format!("{} {}{unknown}", j.prediction, pct(j.confidence))
}

pub fn verdicts(r: &ToolchainReport) -> String {
    let mut s = String::new();
    let _ = writeln!(s, "## Does the controller hide a weak spring?\n");
    let _ = writeln!(
        s,
        "The paper's model on Table 4's faults and on the usual road's at the other corners: the car alone (its built-in road), the passive system (the road FMU's road, held over each step) and the closed loop. The model reads its one channel; sensor noise as in training.\n"
    );
    let _ = writeln!(
        s,
        "| run | road | corner | reduction | true class | car alone | passive system | closed loop |\n|---|---|---|---|---|---|---|---|"
    );
    for v in &r.verdicts {
        let _ = writeln!(
            s,
            "| {} | {} | {} | {} % | {} | {} | {} | {} |",
            v.set,
            v.road,
            v.corner,
            v.reduction,
            v.truth,
            cell(&v.car_alone),
            cell(&v.passive),
            cell(&v.closed_loop)
        );
    }
    let right = |f: fn(&crate::toolchain::study::VerdictRow) -> &Judgement| {
        r.verdicts
            .iter()
            .filter(|v| {
                let j = f(v);
                j.prediction == v.truth && !j.outlier
            })
            .count()
    };
    let _ = writeln!(
        s,
        "\nRight and trusted: car alone {} of {n}, passive system {} of {n}, closed loop {} of {n}.\n",
        right(|v| &v.car_alone),
        right(|v| &v.passive),
        right(|v| &v.closed_loop),
        n = r.verdicts.len()
    );
    s
}
