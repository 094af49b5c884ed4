//! The evaluation's summary: raw CSV, a Markdown report with the paper's tables and SVG
//! charts (average errors per setting as in its Table 5, the error distribution by type
//! per method as in its Fig. 9, tasks solved against rounds as in its Fig. 11, prompts,
//! errors and lines of code per method as in its Fig. 8).

use std::collections::BTreeMap;
use std::fmt::Write;

use super::{CellResult, ERROR_TYPES};

/// One row per cell.
pub fn csv(results: &[CellResult]) -> String {
    let mut out = String::from(
        "task,method,setting,sample,met,solved_at_round,prompts,syntax,runtime,wrong_action,wrong_parameter,total_errors,lines_of_code,condition_recall,working_time_s,llm_error\n",
    );
    for r in results {
        let _ = writeln!(
            out,
            "{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{}",
            r.task,
            r.method,
            r.setting,
            r.sample,
            r.met,
            r.solved_at_round.map_or(String::new(), |n| n.to_string()),
            r.prompts,
            r.first_errors[0],
            r.first_errors[1],
            r.first_errors[2],
            r.first_errors[3],
            r.total_errors,
            r.lines_of_code,
            r.condition_recall,
            r.working_time_s,
            r.llm_error.as_deref().map_or(String::new(), |e| format!("\"{}\"", e.replace('"', "'")))
        );
    }
    out
}

/// Results grouped by a key, in key order.
fn grouped(results: &[CellResult], key: impl Fn(&CellResult) -> String) -> BTreeMap<String, Vec<&CellResult>> {
    let mut groups: BTreeMap<String, Vec<&CellResult>> = BTreeMap::new();
    for r in results {
        groups.entry(key(r)).or_default().push(r);
    }
    groups
}

fn mean(values: impl Iterator<Item = f64>) -> f64 {
    let (sum, n) = values.fold((0.0, 0usize), |(s, n), v| (s + v, n + 1));
    if n == 0 { 0.0 } else { sum / n as f64 }
}

/// The fraction of cells solved by each round 0..=rounds.
fn solved_by_round(cells: &[&CellResult], rounds: u32) -> Vec<f64> {
    (0..=rounds)
        .map(|round| {
            let solved = cells.iter().filter(|c| c.solved_at_round.is_some_and(|r| r <= round)).count();
            solved as f64 / cells.len().max(1) as f64
        })
        .collect()
}

pub fn markdown(results: &[CellResult], rounds: u32) -> String {
    let mut out = String::from("# Evaluation\n\n");
    let _ = writeln!(out, "{} cells; raw results in `results.csv` and `results.json`.\n", results.len());
    out.push_str("## Average errors of the first program per setting (Table 5 layout)\n\n");
    out.push_str("| method | setting | syntax | runtime | wrong action | wrong parameter | total | solved |\n|---|---|---|---|---|---|---|---|\n");
    for (key, cells) in grouped(results, |r| format!("{}\t{}", r.method, r.setting)) {
        let (method, setting) = key.split_once('\t').unwrap_or((&key, ""));
        let averages: Vec<String> =
            (0..4).map(|k| format!("{:.2}", mean(cells.iter().map(|c| c.first_errors[k] as f64)))).collect();
        let total = mean(cells.iter().map(|c| c.first_errors.iter().sum::<u32>() as f64));
        let solved = cells.iter().filter(|c| c.met).count();
        let _ = writeln!(
            out,
            "| {method} | {setting} | {} | {total:.2} | {solved}/{} |",
            averages.join(" | "),
            cells.len()
        );
    }
    out.push_str("\n## Errors by type per method (Fig. 9)\n\n![errors by type](charts/errors-by-type.svg)\n\n");
    out.push_str("## Tasks solved against rounds (Fig. 11)\n\n| method |");
    for round in 0..=rounds {
        let _ = write!(out, " round {round} |");
    }
    out.push_str("\n|---|");
    out.push_str(&"---|".repeat(rounds as usize + 1));
    out.push('\n');
    for (method, cells) in grouped(results, |r| r.method.clone()) {
        let shares: Vec<String> =
            solved_by_round(&cells, rounds).iter().map(|s| format!("{:.0} %", s * 100.0)).collect();
        let _ = writeln!(out, "| {method} | {} |", shares.join(" | "));
    }
    out.push_str("\n![solved against rounds](charts/solved-by-round.svg)\n\n");
    out.push_str("## Prompts, errors and lines of code per method (Fig. 8)\n\n| method | prompts | errors (all rounds) | lines of code |\n|---|---|---|---|\n");
    for (method, cells) in grouped(results, |r| r.method.clone()) {
        let _ = writeln!(
            out,
            "| {method} | {:.2} | {:.2} | {:.1} |",
            mean(cells.iter().map(|c| c.prompts as f64)),
            mean(cells.iter().map(|c| c.total_errors as f64)),
            mean(cells.iter().map(|c| c.lines_of_code as f64))
        );
    }
    out.push_str("\n![prompts, errors and lines of code](charts/prompts-errors-lines.svg)\n");
    out
}

/// The charts, as (file stem, SVG).
pub fn charts(results: &[CellResult], rounds: u32) -> Vec<(&'static str, String)> {
    let by_method = grouped(results, |r| r.method.clone());
    let errors: Vec<(String, Vec<f64>)> = by_method
        .iter()
        .map(|(m, cells)| (m.clone(), (0..4).map(|k| cells.iter().map(|c| c.first_errors[k] as f64).sum()).collect()))
        .collect();
    let solved: Vec<(String, Vec<f64>)> =
        by_method.iter().map(|(m, cells)| (m.clone(), solved_by_round(cells, rounds))).collect();
    let figures: Vec<(String, Vec<f64>)> = by_method
        .iter()
        .map(|(m, cells)| {
            (
                m.clone(),
                vec![
                    mean(cells.iter().map(|c| c.prompts as f64)),
                    mean(cells.iter().map(|c| c.total_errors as f64)),
                    mean(cells.iter().map(|c| c.lines_of_code as f64)),
                ],
            )
        })
        .collect();
    vec![
        ("errors-by-type", stacked_bars("Errors of the first program by type", &ERROR_TYPES, &errors)),
        ("solved-by-round", lines("Share of tasks solved by round", rounds, &solved)),
        (
            "prompts-errors-lines",
            grouped_bars(
                "Per method: prompts, errors, lines of code",
                &["prompts", "errors", "lines of code"],
                &figures,
            ),
        ),
    ]
}

const COLOURS: [&str; 6] = ["#4e79a7", "#f28e2b", "#e15759", "#76b7b2", "#59a14f", "#edc948"];
/// Chart size and margins, pixels.
const WIDTH: f64 = 640.0;
const HEIGHT: f64 = 360.0;
const LEFT: f64 = 60.0;
const TOP: f64 = 40.0;
const BOTTOM: f64 = 60.0;

fn frame(title: &str, body: &str, legend: &[&str]) -> String {
    let mut svg = format!(
        "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{WIDTH}\" height=\"{HEIGHT}\" font-family=\"sans-serif\" font-size=\"12\">\n<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n<text x=\"{LEFT}\" y=\"20\" font-size=\"14\">{}</text>\n",
        escape(title)
    );
    svg.push_str(body);
    for (i, name) in legend.iter().enumerate() {
        let x = LEFT + i as f64 * 130.0;
        let _ = writeln!(
            svg,
            "<rect x=\"{x}\" y=\"{}\" width=\"10\" height=\"10\" fill=\"{}\"/><text x=\"{}\" y=\"{}\">{}</text>",
            HEIGHT - 20.0,
            COLOURS[i % COLOURS.len()],
            x + 14.0,
            HEIGHT - 11.0,
            escape(name)
        );
    }
    svg.push_str("</svg>\n");
    svg
}

fn escape(text: &str) -> String {
    text.replace('&', "&amp;").replace('<', "&lt;").replace('>', "&gt;")
}

/// The plot area's height and the scale for values up to `max`.
fn scale(max: f64) -> (f64, f64) {
    let plot = HEIGHT - TOP - BOTTOM;
    (plot, if max > 0.0 { plot / max } else { 0.0 })
}

fn stacked_bars(title: &str, parts: &[&str], groups: &[(String, Vec<f64>)]) -> String {
    let max = groups.iter().map(|(_, v)| v.iter().sum::<f64>()).fold(0.0, f64::max);
    let (plot, per) = scale(max);
    let slot = (WIDTH - LEFT - 20.0) / groups.len().max(1) as f64;
    let mut body = String::new();
    for (g, (name, values)) in groups.iter().enumerate() {
        let x = LEFT + g as f64 * slot + slot * 0.2;
        let mut y = TOP + plot;
        for (k, value) in values.iter().enumerate() {
            let h = value * per;
            y -= h;
            let _ = writeln!(
                body,
                "<rect x=\"{x:.1}\" y=\"{y:.1}\" width=\"{:.1}\" height=\"{h:.1}\" fill=\"{}\"><title>{}: {value}</title></rect>",
                slot * 0.6,
                COLOURS[k % COLOURS.len()],
                escape(parts[k])
            );
        }
        let _ = writeln!(
            body,
            "<text x=\"{:.1}\" y=\"{:.1}\" text-anchor=\"middle\">{} ({})</text>",
            x + slot * 0.3,
            TOP + plot + 16.0,
            escape(name),
            values.iter().sum::<f64>()
        );
    }
    frame(title, &body, parts)
}

fn grouped_bars(title: &str, measures: &[&str], groups: &[(String, Vec<f64>)]) -> String {
    let max = groups.iter().flat_map(|(_, v)| v.iter().copied()).fold(0.0, f64::max);
    let (plot, per) = scale(max);
    let slot = (WIDTH - LEFT - 20.0) / groups.len().max(1) as f64;
    let bar = slot * 0.7 / measures.len().max(1) as f64;
    let mut body = String::new();
    for (g, (name, values)) in groups.iter().enumerate() {
        for (k, value) in values.iter().enumerate() {
            let (x, h) = (LEFT + g as f64 * slot + slot * 0.15 + k as f64 * bar, value * per);
            let _ = writeln!(
                body,
                "<rect x=\"{x:.1}\" y=\"{:.1}\" width=\"{:.1}\" height=\"{h:.1}\" fill=\"{}\"><title>{}: {value:.2}</title></rect>",
                TOP + plot - h,
                bar * 0.9,
                COLOURS[k % COLOURS.len()],
                escape(measures[k])
            );
        }
        let _ = writeln!(
            body,
            "<text x=\"{:.1}\" y=\"{:.1}\" text-anchor=\"middle\">{}</text>",
            LEFT + g as f64 * slot + slot * 0.5,
            TOP + plot + 16.0,
            escape(name)
        );
    }
    frame(title, &body, measures)
}

fn lines(title: &str, rounds: u32, series: &[(String, Vec<f64>)]) -> String {
    let (plot, per) = scale(1.0);
    let step = (WIDTH - LEFT - 40.0) / rounds.max(1) as f64;
    let mut body = String::new();
    for round in 0..=rounds {
        let _ = writeln!(
            body,
            "<text x=\"{:.1}\" y=\"{:.1}\" text-anchor=\"middle\">{round}</text>",
            LEFT + round as f64 * step,
            TOP + plot + 16.0
        );
    }
    for (k, (_, values)) in series.iter().enumerate() {
        let points: Vec<String> = values
            .iter()
            .enumerate()
            .map(|(r, v)| format!("{:.1},{:.1}", LEFT + r as f64 * step, TOP + plot - v * per))
            .collect();
        let _ = writeln!(
            body,
            "<polyline points=\"{}\" fill=\"none\" stroke=\"{}\" stroke-width=\"2\"/>",
            points.join(" "),
            COLOURS[k % COLOURS.len()]
        );
    }
    let names: Vec<&str> = series.iter().map(|(n, _)| n.as_str()).collect();
    frame(title, &body, &names)
}
