//! The usage text, rendered from the table of commands and flags: the whole of it
//! (`tracksim help`) and one command's with its flags (`tracksim help COMMAND`, `--help`).

use super::table::{self, Category, CommandDef, Flag, COMMANDS};

/// The width the help is wrapped to, in characters.
const WIDTH: usize = 100;
/// The widest flag column before its help moves to the next line.
const FLAG_COLUMN: usize = 30;

const HEAD: &str = "tracksim: simulate a tracked vehicle on soil (3-DOF model after paper A)";

/// The closing notes of every usage text.
const NOTES: &str = "\
every flag at most once; a flag the command or input mode does not use is refused.
exit status: 0 success, 1 the run failed (diverged, step budget spent, output failed),
             2 bad arguments, parameters or input files";

/// Words of `text` in lines of at most `width` characters, each after `indent` spaces.
fn wrap(text: &str, indent: usize, width: usize) -> String {
    let mut out = String::new();
    let mut line = String::new();
    for word in text.split_whitespace() {
        if !line.is_empty() && indent + line.len() + 1 + word.len() > width {
            out += &format!("{:indent$}{line}\n", "");
            line.clear();
        }
        if !line.is_empty() {
            line.push(' ');
        }
        line.push_str(word);
    }
    if !line.is_empty() {
        out += &format!("{:indent$}{line}\n", "");
    }
    out
}

/// A command's usage lines and its summary.
fn synopsis(c: &CommandDef) -> String {
    let mut out = String::new();
    for form in c.forms {
        out += format!("  tracksim {} {form}", c.name).trim_end();
        out.push('\n');
    }
    out + &wrap(c.summary, 6, WIDTH)
}

/// `--name VALUE` of a flag.
fn flag_label(f: &Flag) -> String {
    match f.value {
        Some(v) => format!("{} {v}", f.name),
        None => f.name.to_string(),
    }
}

/// The whole usage: every command with its summary, then the notes.
pub(crate) fn usage() -> String {
    let mut out = format!("{HEAD}\n\nusage:\n");
    for c in COMMANDS {
        out += &synopsis(c);
    }
    out + &format!("\n`tracksim help COMMAND` lists a command's flags.\n{NOTES}\n")
}

/// One command's usage: its lines, its summary, its flags by category, then the notes.
pub(crate) fn usage_of(c: &CommandDef) -> String {
    let mut out = format!("usage:\n{}", synopsis(c));
    let flags: Vec<&Flag> = table::flags_of(c.cmd).collect();
    let column = flags
        .iter()
        .map(|f| flag_label(f).len() + 4)
        .filter(|&w| w <= FLAG_COLUMN)
        .max()
        .unwrap_or(0);
    for (category, heading) in Category::ALL {
        let of: Vec<&&Flag> = flags.iter().filter(|f| f.category == category).collect();
        if of.is_empty() {
            continue;
        }
        out += &format!("\n{heading}:\n");
        for f in of {
            let label = format!("  {}", flag_label(f));
            let help = wrap(f.help, column, WIDTH);
            if label.len() + 2 <= column {
                out += &format!("{label:column$}{}", help.trim_start());
            } else {
                out += &format!("{label}\n{help}");
            }
        }
    }
    out + &format!("\n{NOTES}\n")
}

#[cfg(test)]
mod tests {
    use super::super::{parse, Command};
    use super::*;

    /// The flags a usage text shows.
    fn shown(text: &str) -> Vec<String> {
        text.lines()
            .filter_map(|l| l.strip_prefix("  --"))
            .map(|l| format!("--{}", l.split_whitespace().next().unwrap_or("")))
            .collect()
    }

    /// Every command's help shows exactly the flags its parser takes: each shown flag is taken
    /// (asked without its value, it says it needs one), each flag of another command refused.
    #[test]
    fn each_command_takes_the_flags_its_help_shows() {
        let every: Vec<&str> = table::FLAGS.iter().map(|f| f.name).collect();
        for c in COMMANDS {
            let own = shown(&usage_of(c));
            if c.cmd == table::Cmd::Help {
                // `help` takes a command's name, no flags
                assert!(own.is_empty());
                continue;
            }
            for name in &every {
                let flag = table::FLAGS.iter().find(|f| f.name == *name).unwrap();
                let argv: Vec<String> = [c.name, name]
                    .iter()
                    .map(|s| s.to_string())
                    .chain(flag.value.is_none().then(|| String::from("--nope")))
                    .collect();
                let err = match parse(&argv) {
                    Err(e) => e.0,
                    Ok(Command::Help(_)) => "help".into(),
                    Ok(_) => "parsed".into(),
                };
                let refused = err.contains(&format!("no option `{name}`"))
                    || err.contains("takes no arguments");
                assert_eq!(
                    refused,
                    !own.iter().any(|f| f == name),
                    "{} {name}: {err}",
                    c.name
                );
            }
        }
    }

    #[test]
    fn the_usage_lists_every_command_and_wraps() {
        let text = usage();
        for c in COMMANDS {
            assert!(
                text.contains(&format!("  tracksim {}", c.name)),
                "{}",
                c.name
            );
            for line in usage_of(c).lines() {
                assert!(
                    line.len() <= WIDTH || !line.contains(' '),
                    "{}: {line}",
                    c.name
                );
            }
        }
        assert!(
            shown(&text).is_empty(),
            "the whole usage names commands only"
        );
    }
}
