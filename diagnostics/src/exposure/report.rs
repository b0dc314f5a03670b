//! The driver's exposure as markdown: a summary per road, then every cell.

use std::fmt::Write;

use crate::exposure::iso2631::{CAUTION_AW, CAUTION_VDV, hours_text};
use crate::exposure::study::ExposureRow;

/// The driver's exposure: a summary per road, then every cell.
pub fn exposure(rows: &[ExposureRow]) -> String {
    let mut s = String::new();
    let Some(first) = rows.first() else {
        return s;
    };
    let e = &first.exposure;
    let seat = if first.channel == "acc_seat" {
        " (the body's vertical acceleration under the driver's seat)"
    } else {
        ""
    };
    let _ = writeln!(
        s,
        "\n## Beyond the paper: the driver's exposure (ISO 2631-1)\n\n\
         `{}`{seat}, {} weighted in the frequency domain, \
         over {:.0} s of the faulted run; valid up to {} Hz (half the sampling rate). \
         A(8) and the daily VDV assume {} h a day at the wheel. \
         Health guidance caution zone (Annex B): A(8) {}-{} m/s2, daily VDV {}-{} m/s^1.75.\n",
        first.channel,
        e.weighting.name(),
        e.duration,
        e.valid_up_to_hz,
        e.daily_hours,
        CAUTION_AW.0,
        CAUTION_AW.1,
        CAUTION_VDV.0,
        CAUTION_VDV.1,
    );
    let _ = writeln!(
        s,
        "| road | a_w healthy | a_w worst fault | change | caution zone after, healthy | after, worst fault |\n|---|---|---|---|---|---|"
    );
    for of_road in rows.chunk_by(|a, b| a.road == b.road) {
        let (best, worst) = (&of_road[0], &of_road[of_road.len() - 1]);
        let _ = writeln!(
            s,
            "| {} | {:.3} m/s2 ({:.0} %) | {:.3} m/s2 ({:.0} %) | {:+.0} % | {} | {} |",
            best.label,
            best.exposure.a_w,
            best.reduction,
            worst.exposure.a_w,
            worst.reduction,
            100.0 * (worst.exposure.a_w / best.exposure.a_w - 1.0),
            hours_text(best.exposure.caution_hours),
            hours_text(worst.exposure.caution_hours),
        );
    }
    let _ = writeln!(
        s,
        "\n| road | reduction | a_w (m/s2) | MTVV (m/s2) | crest factor | VDV (m/s^1.75) | A(8) (m/s2) | zone | caution zone after | comfort |\n|---|---|---|---|---|---|---|---|---|---|"
    );
    for r in rows {
        let e = &r.exposure;
        let _ = writeln!(
            s,
            "| {} | {:.0} % | {:.3} | {:.3} | {:.2}{} | {:.3} | {:.3} | {} | {} | {} |",
            r.label,
            r.reduction,
            e.a_w,
            e.mtvv,
            e.crest_factor,
            if e.basic_method_valid { "" } else { " (> 9)" },
            e.vdv,
            e.a8,
            e.zone.label(),
            hours_text(e.caution_hours),
            e.comfort,
        );
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::exposure::iso2631::{Exposure, HealthParams};

    #[test]
    fn the_exposure_section_names_the_channel_it_judged() {
        let signal: Vec<f64> = (0..3000).map(|i| (0.05 * i as f64).sin()).collect();
        let judged = Exposure::assess(&signal, 100.0, 500, &HealthParams::default()).unwrap();
        let row = |channel: &str| ExposureRow {
            road: "sine".into(),
            label: "5-mm sinusoidal".into(),
            channel: channel.into(),
            reduction: 0.0,
            exposure: judged.clone(),
        };
        let seat = exposure(&[row("acc_seat")]);
        assert!(
            seat.contains("`acc_seat` (the body's vertical acceleration under the driver's seat)")
        );
        let corner = exposure(&[row("acc_corner1")]);
        assert!(corner.contains("`acc_corner1`, Wk weighted"), "{corner}");
        assert!(!corner.contains("seat"), "{corner}");
    }
}
