//! The study's own report template, rendered within bounds (finding 8 of the review of
//! issue 28: a template of nested loops ran for ever, one of doubling `replace` filters
//! asked for 2 GB). A template is the study's, so any study file may hold one; its
//! rendering is held to:
//!
//! * [`FUEL`] minijinja instructions (a loop of loops stops at once with "out of fuel");
//! * [`MAX_OUTPUT`] bytes of HTML (the output is written through a capped writer: a
//!   100 MB page stops at the cap);
//! * and, as fuel alone cannot bound memory (each `replace` one instruction, its string
//!   twice as long), the program renders it in a child process of its own binary with a
//!   memory, CPU-time and wall-time limit (`app::sandbox`, set with
//!   [`set_own_renderer`]); a library caller without that renderer gets the first two
//!   bounds only.
//!
//! Every refusal is bad input (exit code 2) naming the template and the bound. The
//! context is handed over as JSON ([`serde_json::Value`]), in the child and without it
//! alike, so both render the same bytes.

use super::ReportError;
use std::sync::OnceLock;

/// Most minijinja instructions the study's own template may take (the standard report
/// template takes some 9 000 for a study of one case: this is room for two thousand).
pub const FUEL: u64 = 20_000_000;

/// Most bytes of HTML the study's own template may write (64 MiB; the standard report of
/// one case is some 200 kB).
pub const MAX_OUTPUT: usize = 64 << 20;

/// A renderer of the study's own template: (what it is, for messages; its file name;
/// its text; the context as JSON) → the page's body.
pub type OwnRenderer = fn(&str, &str, &str, &serde_json::Value) -> Result<String, ReportError>;

static RENDERER: OnceLock<OwnRenderer> = OnceLock::new();

/// Set the renderer of the study's own templates (the program's: a child process with
/// limits); the first call wins.
pub fn set_own_renderer(f: OwnRenderer) {
    let _ = RENDERER.set(f);
}

/// The study's own template rendered by the renderer set ([`set_own_renderer`]), else
/// here with the fuel and output bounds.
pub fn render_own(
    what: &str,
    name: &str,
    template: &str,
    ctx: &impl serde::Serialize,
) -> Result<String, ReportError> {
    let value = serde_json::to_value(ctx)
        .map_err(|e| ReportError::Template(format!("{what}: its context: {e}")))?;
    match RENDERER.get() {
        Some(f) => f(what, name, template, &value),
        None => render_bounded(what, name, template, &value),
    }
}

/// A writer that refuses to grow beyond [`MAX_OUTPUT`] bytes.
struct Capped {
    out: Vec<u8>,
    over: bool,
}

impl std::io::Write for Capped {
    fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
        if self.out.len() + buf.len() > MAX_OUTPUT {
            self.over = true;
            return Err(std::io::Error::other("output cap"));
        }
        self.out.extend_from_slice(buf);
        Ok(buf.len())
    }
    fn flush(&mut self) -> std::io::Result<()> {
        Ok(())
    }
}

/// Render `template` (named `name`, `what` in messages) with `ctx` in this process, with
/// the setup of every wearwork page (strict undefined, HTML escaping), at most [`FUEL`]
/// instructions and [`MAX_OUTPUT`] bytes.
pub fn render_bounded(
    what: &str,
    name: &str,
    template: &str,
    ctx: &serde_json::Value,
) -> Result<String, ReportError> {
    let mut env = minijinja::Environment::new();
    env.set_undefined_behavior(minijinja::UndefinedBehavior::Strict);
    env.set_auto_escape_callback(|_| minijinja::AutoEscape::Html);
    env.set_fuel(Some(FUEL));
    let fail = |e: minijinja::Error| ReportError::Template(format!("{what}: {e:#}"));
    env.add_template_owned(name.to_string(), template.to_string())
        .map_err(fail)?;
    let tpl = env.get_template(name).map_err(fail)?;
    let mut w = Capped {
        out: Vec::new(),
        over: false,
    };
    let done = tpl.render_captured_to(minijinja::Value::from(minijinja::value::Serde(ctx)), &mut w);
    if w.over {
        return Err(ReportError::Template(format!(
            "{what}: it writes more than {} MiB of HTML (the most a report may have): a loop without end, or one far too large?",
            MAX_OUTPUT >> 20
        )));
    }
    match done {
        Ok(_) => {}
        Err(e) if e.kind() == minijinja::ErrorKind::OutOfFuel => {
            return Err(ReportError::Template(format!(
                "{what}: it takes more than {FUEL} template instructions (the most a report may take): a loop without end, or one far too large?"
            )));
        }
        Err(e) => return Err(fail(e)),
    }
    String::from_utf8(w.out)
        .map_err(|_| ReportError::Template(format!("{what}: it wrote text that is not UTF-8")))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn loops_and_huge_outputs_are_bounded() {
        let ctx = serde_json::json!({"n": 3});
        let ok = render_bounded("t", "t.html", "{{ n }}", &ctx).unwrap();
        assert_eq!(ok, "3");
        let loops =
            "{% for a in range(10000) %}{% for b in range(10000) %}x{% endfor %}{% endfor %}";
        let e = render_bounded("t", "t.html", loops, &ctx)
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("more than 20000000 template instructions"),
            "{e}"
        );
        let big = serde_json::json!({"big": "x".repeat(1 << 20)});
        let wide = "{% for a in range(70) %}{{ big }}{% endfor %}";
        let e = render_bounded("t", "t.html", wide, &big)
            .unwrap_err()
            .to_string();
        assert!(e.contains("more than 64 MiB of HTML"), "{e}");
    }
}
