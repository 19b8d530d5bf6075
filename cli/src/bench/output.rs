//! The table and the JSON object of a bench run.

use super::{resample, Report};
use crate::json::number as num;

fn esc(s: &str) -> String {
    s.chars()
        .flat_map(|c| match c {
            '"' => vec!['\\', '"'],
            '\\' => vec!['\\', '\\'],
            c if (c as u32) < 0x20 => format!("\\u{:04x}", c as u32).chars().collect(),
            c => vec![c],
        })
        .collect()
}

/// The JSON object.
pub fn json(r: &Report) -> String {
    let mut s = format!(
        "{{\"cpu\": \"{}\", \"threads\": {}, \"results\": [",
        esc(&r.cpu),
        r.threads
    );
    for (i, x) in r.results.iter().enumerate() {
        if i > 0 {
            s.push_str(",\n  ");
        } else {
            s.push_str("\n  ");
        }
        s.push_str(&format!(
            "{{\"kernel\": \"{}\", \"form\": \"{}\", \"precision\": \"{}\", \"layout\": \"{}\", \"n\": {}, \
             \"ns_per_item\": {}, \"floor_ns_per_item\": {}, \"ratio_to_floor\": {}, \
             \"compute_ns_per_item\": {}, \"ratio_to_limit\": {}, \"max_abs_error\": {}}}",
            x.kernel,
            x.form,
            x.precision,
            x.layout,
            x.n,
            num(x.ns_per_item),
            num(x.floor_ns_per_item),
            num(x.ns_per_item / x.floor_ns_per_item),
            x.compute_ns_per_item.map_or("null".into(), num),
            num(x.ns_per_item / x.limit()),
            x.max_abs_error.map_or("null".into(), num)
        ));
    }
    s.push_str("\n]");
    if !r.scaling.is_empty() {
        s.push_str(", \"scaling\": [");
        for (i, x) in r.scaling.iter().enumerate() {
            s.push_str(if i > 0 { ",\n  " } else { "\n  " });
            s.push_str(&format!(
                "{{\"op\": \"resample\", \"method\": \"{}\", \"filter\": \"bilinear\", \
                 \"from\": \"equirect {}x{} RGB\", \"to\": \"cubemap {}x{}\", \"texels\": {}, \
                 \"threads\": {}, \"samples\": {}, \"ns_per_texel\": {}, \
                 \"floor_ns_per_texel\": {}, \"floor_gb_per_s\": {}, \"ratio_to_floor\": {}, \
                 \"stream_ns_per_texel\": {}, \"stream_gb_per_s\": {}, \"ratio_to_stream\": {}, \
                 \"into_ns_per_texel\": {}, \"into_ratio_to_stream\": {}}}",
                x.method,
                resample::SOURCE.0,
                resample::SOURCE.1,
                6 * x.face,
                x.face,
                x.texels,
                x.threads,
                x.samples,
                num(x.ns_per_texel),
                num(x.floor_ns_per_texel),
                num(resample::TEXEL_BYTES as f64 / x.floor_ns_per_texel),
                num(x.ns_per_texel / x.floor_ns_per_texel),
                num(x.stream_ns_per_texel),
                num(resample::TEXEL_BYTES as f64 / x.stream_ns_per_texel),
                num(x.ns_per_texel / x.stream_ns_per_texel),
                num(x.into_ns_per_texel),
                num(x.into_ns_per_texel / x.stream_ns_per_texel)
            ));
        }
        s.push_str("\n]");
    }
    if !r.peaks.is_empty() {
        s.push_str(", \"peaks\": [");
        for (i, x) in r.peaks.iter().enumerate() {
            s.push_str(if i > 0 { ",\n  " } else { "\n  " });
            s.push_str(&format!(
                "{{\"precision\": \"{}\", \"level\": \"{}\", \"op\": \"{}\", \"per_ns\": {}}}",
                x.precision,
                x.level,
                x.op,
                num(x.per_ns)
            ));
        }
        s.push_str("\n]");
    }
    if !r.eval.is_empty() {
        s.push_str(", \"eval\": [");
        for (i, x) in r.eval.iter().enumerate() {
            s.push_str(if i > 0 { ",\n  " } else { "\n  " });
            s.push_str(&format!(
                "{{\"kernel\": \"{}\", \"form\": \"{}\", \"precision\": \"{}\", \"rows\": {}, \
                 \"samples\": {}, \"rows_per_second\": {}, \"bytes_in\": {}, \"bytes_out\": {}}}",
                x.kernel,
                x.form,
                x.precision,
                x.rows,
                x.samples,
                num(x.rows_per_second),
                x.bytes_in,
                x.bytes_out
            ));
        }
        s.push_str("\n]");
    }
    s.push_str("}\n");
    s
}

/// The table.
pub fn table(r: &Report) -> String {
    let mut s = format!("cpu: {}, threads: {}\n", r.cpu, r.threads);
    if !r.results.is_empty() {
        s.push_str(&format!(
            "{:<13} {:<19} {:<4} {:<4} {:>8} {:>10} {:>10} {:>6} {:>10} {:>6} {:>10}\n",
            "kernel",
            "form",
            "prec",
            "lay",
            "n",
            "ns/item",
            "floor",
            "ratio",
            "compute",
            "×limit",
            "max err"
        ));
    }
    for x in &r.results {
        s.push_str(&format!(
            "{:<13} {:<19} {:<4} {:<4} {:>8} {:>10.3} {:>10.3} {:>6.2} {:>10} {:>6.2} {:>10}\n",
            x.kernel,
            x.form,
            x.precision,
            x.layout,
            x.n,
            x.ns_per_item,
            x.floor_ns_per_item,
            x.ns_per_item / x.floor_ns_per_item,
            x.compute_ns_per_item
                .map_or("—".into(), |c| format!("{c:.3}")),
            x.ns_per_item / x.limit(),
            x.max_abs_error.map_or("—".into(), |e| format!("{e:.2e}"))
        ));
    }
    for (i, x) in r.peaks.iter().enumerate() {
        let first =
            i == 0 || (r.peaks[i - 1].precision, r.peaks[i - 1].level) != (x.precision, x.level);
        if first {
            s.push_str(&format!(
                "compute peak, {} at {} (ops/ns):",
                x.precision, x.level
            ));
        }
        s.push_str(&format!(" {} {:.2}", x.op, x.per_ns));
        if r.peaks
            .get(i + 1)
            .is_none_or(|y| (y.precision, y.level) != (x.precision, x.level))
        {
            s.push('\n');
        }
    }
    for x in &r.scaling {
        s.push_str(&format!(
            "resample {:<6} bilinear, equirect {}x{} RGB -> cubemap {}x{} ({} texels), {} thread(s): {:.2} ns/texel, \
             output floor {:.2} ns/texel ({:.2} GB/s), {:.1}x; stream floor {:.2} ns/texel ({:.2} GB/s), {:.1}x; \
             into a reused map {:.2} ns/texel, {:.1}x the stream floor\n",
            x.method,
            resample::SOURCE.0,
            resample::SOURCE.1,
            6 * x.face,
            x.face,
            x.texels,
            x.threads,
            x.ns_per_texel,
            x.floor_ns_per_texel,
            resample::TEXEL_BYTES as f64 / x.floor_ns_per_texel,
            x.ns_per_texel / x.floor_ns_per_texel,
            x.stream_ns_per_texel,
            resample::TEXEL_BYTES as f64 / x.stream_ns_per_texel,
            x.ns_per_texel / x.stream_ns_per_texel,
            x.into_ns_per_texel,
            x.into_ns_per_texel / x.stream_ns_per_texel
        ));
    }
    for x in &r.eval {
        s.push_str(&format!(
            "eval {} --form {} --precision {}: {} rows ({:.1} MB in, {:.1} MB out), {:.3} M rows/s\n",
            x.kernel,
            x.form,
            x.precision,
            x.rows,
            x.bytes_in as f64 / 1e6,
            x.bytes_out as f64 / 1e6,
            x.rows_per_second / 1e6
        ));
    }
    s
}
