//! Formatting of runs: CSV (header row, SI units, shortest round-trip numbers) and JSON.

use core::fmt::Write;

use tracksim_core::Scenario;

/// The JSON document up to its rows: preset, configuration, input, columns with units, notes,
/// then the opening of `"rows": [`; [`json_tail`] closes it with the solver work.
pub fn json_head(
    preset: &str,
    scenario: &Scenario,
    columns: &[String],
    units: &[&str],
    notes: &[String],
) -> String {
    let doc = serde_json::json!({
        "preset": preset,
        "config": scenario.config,
        "input": scenario.input,
        "columns": columns,
        "units": units,
        "notes": notes,
    });
    let text = serde_json::to_string_pretty(&doc).unwrap_or_else(|_| "{}".into());
    let body = text.trim_end().strip_suffix('}').unwrap_or("{").trim_end();
    format!("{body},\n  \"rows\": [")
}

/// The end of the JSON document after its rows.
pub fn json_tail(stats: &tracksim_core::integrate::Stats) -> String {
    let stats = serde_json::to_string(stats).unwrap_or_else(|_| "{}".into());
    format!("\n  ],\n  \"stats\": {stats}\n}}\n")
}

/// Progress on standard error for work that takes more than about 2 s of wall time: one line
/// every 2 s with the fraction done and the time left at this pace.
pub struct Progress {
    what: &'static str,
    start: std::time::Instant,
    last: Option<std::time::Instant>,
    count: u32,
}

impl Progress {
    /// Start the clock for `what` ("the run", "validation", "the fit").
    pub fn new(what: &'static str) -> Self {
        Self {
            what,
            start: std::time::Instant::now(),
            last: None,
            count: 0,
        }
    }

    /// Report `fraction` done (0..1); cheap enough to call for every sample (it looks at the
    /// clock every 256 calls).
    pub fn update(&mut self, fraction: f64) {
        self.count = self.count.wrapping_add(1);
        if self.count % 256 != 0 {
            return;
        }
        self.now(fraction);
    }

    /// Report `fraction` done, looking at the clock now (for work reported seldom).
    pub fn now(&mut self, fraction: f64) {
        let now = std::time::Instant::now();
        let since = now
            .duration_since(self.last.unwrap_or(self.start))
            .as_secs_f64();
        if since > 2.0 {
            let elapsed = now.duration_since(self.start).as_secs_f64();
            let f = fraction.clamp(1e-6, 1.0);
            eprintln!(
                "tracksim: {} {:.0} % done, {elapsed:.0} s so far, about {:.0} s to go",
                self.what,
                100.0 * f,
                elapsed * (1.0 - f) / f
            );
            self.last = Some(now);
        }
    }

    /// The work ended.
    pub fn done(&self) {
        if self.last.is_some() {
            eprintln!(
                "tracksim: {} done in {:.1} s",
                self.what,
                self.start.elapsed().as_secs_f64()
            );
        }
    }
}

/// Paper A's validation figures beside ours, as a text table.
pub fn validation_table(v: &tracksim_core::validation::Validation) -> String {
    let mut s = String::new();
    let _ = writeln!(
        s,
        "{:<52} {:>9} {:>9} {:>7}",
        "RMS percentage error", "tracksim", "paper A", "points"
    );
    for r in &v.rows {
        let ours = match r.ours_percent {
            Some(p) if p.is_finite() => format!("{p:>8.3}%"),
            _ => "     n/a ".into(),
        };
        let _ = writeln!(
            s,
            "{:<52} {ours} {:>8.2}% {:>7}{}",
            r.what,
            r.paper_percent,
            r.points,
            if r.ours_percent.is_none() {
                "  (no point could be compared)"
            } else {
                ""
            }
        );
    }
    for (k, name) in ["right turn", "left turn"].iter().enumerate() {
        let (c2, c4, clamped) = v.manoeuvre_bytes[k];
        let _ = writeln!(
            s,
            "bytes for paper A's {name}: ch2 = {c2}, ch4 = {c4}{}",
            if clamped {
                " (clamped: the request is outside the table)"
            } else {
                ""
            }
        );
    }
    s
}

/// The fitted values as a text table, under the core's headings ([`tracksim_core::fit::Fitted::HEADINGS`]).
pub fn fitted_table(r: &tracksim_core::fit::FitResult) -> String {
    use tracksim_core::fit::Fitted;
    let line = |c: &[&str]| {
        format!(
            "{:<10} {:>12} {:>14} {:>12}  {}\n",
            c[0], c[1], c[2], c[3], c[4]
        )
    };
    let mut s = line(&Fitted::HEADINGS);
    for p in &r.params {
        let c = p.cells();
        s += &line(&c.each_ref().map(String::as_str));
    }
    s += &format!("to predict with these values: {}\n", set_flags(r));
    s
}

/// The fitted model's values as `--set KEY=VALUE` flags (the clock offset, a property of the
/// log, left out), to pass to `compare`, `steady` or `simulate` on other data: each value in
/// the shortest text that reads back to the same number.
pub fn set_flags(r: &tracksim_core::fit::FitResult) -> String {
    r.model_values()
        .iter()
        .map(|(key, value)| format!("--set {key}={value}"))
        .collect::<Vec<_>>()
        .join(" ")
}
