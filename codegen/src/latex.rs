//! LaTeX for the exact types of [`crate::exact`], as `docs/derivations.md` shows
//! them in `$…$` and `$$…$$` (rendered by GitHub's MathJax): rationals as
//! `\frac{p}{q}`, radicals as `\sqrt{b}` inside the fraction
//! (`\frac{i\sqrt{5}}{4}` is `(1/4)·i√5`), the imaginary unit `i`, variables with
//! subscripts (`q_0`, `F_{01}`, `r_{10}`, `u_x`, `\rho`) and every power in braces
//! (`C^{4}`, `u^{-2}`). Terms come in the order of the `Display` impls. Long
//! sums are broken over the lines of an `aligned` environment ([`aligned`]).
//!
//! [`check_markdown`] checks a page's math structurally: balanced `$`, braces
//! and environments, only the commands of [`COMMANDS`], display blocks that
//! Markdown leaves alone (no blank line, no line that Markdown would read as a
//! list, quote, heading or table), inline math not glued to a word, and the
//! guards of [`check_math`] against GitHub's Markdown-before-math bugs (no `\,`,
//! no `}_a`: the printers write thin-space-free math and `}_ a`).

use crate::exact::poly::VARS;
use crate::exact::{Num, Poly, Rational};

/// A signed term: `(negative, body)`, the body without its sign.
pub type Term = (bool, String);

/// The LaTeX commands (without `\`) that the generated math uses; all are in
/// MathJax's default TeX input, which GitHub renders.
pub const COMMANDS: &[&str] = &[
    "aligned",
    "bar",
    "begin",
    "beta",
    "binom",
    "cdot",
    "cos",
    "cot",
    "dots",
    "ell",
    "end",
    "frac",
    "geq",
    "hat",
    "in",
    "langle",
    "left",
    "mathbb",
    "mathrm",
    "omega",
    "overline",
    "pi",
    "pmatrix",
    "psi",
    "qquad",
    "quad",
    "rangle",
    "rho",
    "right",
    "rvert",
    "lvert",
    "sin",
    "sqrt",
    "sum",
    "text",
    "theta",
    "times",
    "top",
    "varepsilon",
    "varphi",
];

/// Environments allowed by [`check_markdown`].
pub const ENVIRONMENTS: &[&str] = &["aligned", "pmatrix"];

/// Joins signed terms: `a + b - c`, `-a`; `0` for none.
pub fn join(terms: &[Term]) -> String {
    if terms.is_empty() {
        return "0".into();
    }
    let (neg, first) = &terms[0];
    format!(
        "{}{first}{}",
        if *neg { "-" } else { "" },
        signed(&terms[1..])
    )
}

/// Signed terms each with its binary sign: ` + a - b`.
fn signed(terms: &[Term]) -> String {
    terms
        .iter()
        .map(|(neg, body)| format!(" {} {body}", if *neg { '-' } else { '+' }))
        .collect()
}

/// A rational: `3`, `-\frac{1}{24}`.
pub fn rational(r: Rational) -> String {
    let n = r.num().unsigned_abs();
    let body = if r.den() == 1 {
        n.to_string()
    } else {
        format!("\\frac{{{n}}}{{{}}}", r.den())
    };
    join(&[(r.num() < 0, body)])
}

/// `c · [i] · √b` as one term: the integer, `i` and the radical on the numerator.
fn unit_term(c: Rational, imag: bool, b: u64) -> Term {
    let n = c.num().unsigned_abs();
    let mut top = String::new();
    if n != 1 || (!imag && b == 1) {
        top.push_str(&n.to_string());
    }
    if imag {
        top.push('i');
    }
    if b != 1 {
        top.push_str(&format!("\\sqrt{{{b}}}"));
    }
    let body = if c.den() == 1 {
        top
    } else {
        format!("\\frac{{{top}}}{{{}}}", c.den())
    };
    (c.num() < 0, body)
}

/// The terms of a field element: per radicand (increasing), real then imaginary.
pub fn num_terms(n: &Num) -> Vec<Term> {
    n.terms()
        .flat_map(|(b, x, y)| {
            [(x, false), (y, true)]
                .into_iter()
                .filter(|(c, _)| !c.is_zero())
                .map(move |(c, imag)| unit_term(c, imag, b))
        })
        .collect()
}

/// A field element: `\frac{\sqrt{5}}{2}`, `-2i\sqrt{5}`, `1 + i`.
pub fn num(n: &Num) -> String {
    join(&num_terms(n))
}

/// A variable's (or program input's) name: `q_0`, `F_{01}`, `u_x`, `\rho`,
/// `\varphi` (input `phi`), `C`.
pub fn var_name(name: &str) -> String {
    match name {
        "rho" => return "\\rho".into(),
        "theta" => return "\\theta".into(),
        "phi" => return "\\varphi".into(),
        "psi" => return "\\psi".into(),
        "sq" => return "\\mathrm{sq}".into(),
        _ => {}
    }
    match name.find(|c: char| c.is_ascii_digit()) {
        Some(i) if i > 0 => {
            let (l, d) = name.split_at(i);
            if d.len() == 1 {
                format!("{l}_{d}")
            } else {
                format!("{l}_{{{d}}}")
            }
        }
        _ if name.len() == 2 && name.starts_with('u') => format!("u_{}", &name[1..]),
        _ => name.into(),
    }
}

/// `x` or `x^{e}` (empty for `e = 0`).
pub fn power(x: &str, e: i64) -> String {
    match e {
        0 => String::new(),
        1 => x.into(),
        _ => format!("{x}^{{{e}}}"),
    }
}

/// A product of powers, factors separated by spaces, skipping empty ones.
pub fn product<S: AsRef<str>>(factors: &[S]) -> String {
    factors
        .iter()
        .map(|f| f.as_ref())
        .filter(|f| !f.is_empty())
        .collect::<Vec<_>>()
        .join(" ")
}

/// The terms of a polynomial, in the order of its `Display` impl; a coefficient
/// of several terms is parenthesized, a constant's terms are kept apart.
pub fn poly_terms(p: &Poly) -> Vec<Term> {
    let mut terms: Vec<_> = p.terms().collect();
    terms.reverse();
    let mut out = Vec::new();
    for (m, k) in terms {
        let factors: Vec<String> = m
            .iter()
            .enumerate()
            .map(|(i, &e)| power(&var_name(VARS[i].0), e as i64))
            .collect();
        let mono = product(&factors);
        let mut c = num_terms(k);
        if mono.is_empty() {
            out.append(&mut c);
        } else if c.len() == 1 {
            let (neg, body) = c.pop().expect("one term");
            let body = if body == "1" {
                mono
            } else {
                format!("{body} {mono}")
            };
            out.push((neg, body));
        } else {
            out.push((false, format!("\\left({}\\right) {mono}", join(&c))));
        }
    }
    out
}

/// A polynomial on one line.
pub fn poly(p: &Poly) -> String {
    join(&poly_terms(p))
}

/// A matrix of field elements as a `pmatrix`.
pub fn matrix<R: AsRef<[Num]>>(rows: &[R]) -> String {
    let rows: Vec<String> = rows
        .iter()
        .map(|r| r.as_ref().iter().map(num).collect::<Vec<_>>().join(" & "))
        .collect();
    format!(
        "\\begin{{pmatrix}} {} \\end{{pmatrix}}",
        rows.join(" \\\\ ")
    )
}

/// Equations `lhs = t₁ + t₂ + …` as one `aligned` environment (one source line
/// per rendered line): at most `per_line` terms a line, continuation lines
/// indented by `\quad` and starting with their sign.
pub fn aligned(rows: &[(String, Vec<Term>)], per_line: usize) -> String {
    let mut lines = Vec::new();
    for (lhs, terms) in rows {
        if terms.is_empty() {
            lines.push(format!("{lhs} &= 0"));
            continue;
        }
        for (i, chunk) in terms.chunks(per_line.max(1)).enumerate() {
            let line = if i == 0 {
                format!("{lhs} &= {}", join(chunk))
            } else {
                // `{}` makes the leading sign binary.
                format!("&\\quad {{}}{}", signed(chunk))
            };
            lines.push(line);
        }
    }
    format!(
        "\\begin{{aligned}}\n{}\n\\end{{aligned}}",
        lines.join(" \\\\\n")
    )
}

/// A display block: `$$`, the math, `$$`, each on its own line.
pub fn display(math: &str) -> String {
    format!("$$\n{math}\n$$")
}

/// Checks one formula: balanced braces, matching `\begin`/`\end` of
/// [`ENVIRONMENTS`], every command in [`COMMANDS`]; and two guards against
/// Markdown processing the math as text (GitHub's known bugs): no backslash
/// before ASCII punctuation (Markdown reads `\,` as `,`) except the `\\` of an
/// environment's line break, and no `_` after a non-alphanumeric character
/// unless a space follows (`}_a` could open emphasis; write `}_ a`).
pub fn check_math(s: &str) -> Result<(), String> {
    let chars: Vec<char> = s.chars().collect();
    let (mut depth, mut envs, mut i) = (0i32, Vec::<String>::new(), 0);
    while i < chars.len() {
        match chars[i] {
            '_' if (i == 0 || !chars[i - 1].is_alphanumeric())
                && chars.get(i + 1) != Some(&' ') =>
            {
                return Err(format!("`_` after a non-alphanumeric character in `{s}`"));
            }
            '\\' => {
                let start = i + 1;
                let mut j = start;
                while j < chars.len() && chars[j].is_ascii_alphabetic() {
                    j += 1;
                }
                if j == start {
                    // A backslash before a non-letter: only `\\` inside an environment.
                    if chars.get(start) != Some(&'\\') || envs.is_empty() {
                        let c: String = chars[i..(i + 2).min(chars.len())].iter().collect();
                        return Err(format!("`{c}` (Markdown may eat the backslash) in `{s}`"));
                    }
                    i += 2;
                    continue;
                }
                let cmd: String = chars[start..j].iter().collect();
                if !COMMANDS.contains(&cmd.as_str()) {
                    return Err(format!("unknown command \\{cmd} in `{s}`"));
                }
                if cmd == "begin" || cmd == "end" {
                    let rest: String = chars[j..].iter().collect();
                    let env = rest
                        .strip_prefix('{')
                        .and_then(|r| r.split_once('}'))
                        .map(|(e, _)| e.to_string())
                        .ok_or_else(|| format!("\\{cmd} without {{environment}} in `{s}`"))?;
                    if !ENVIRONMENTS.contains(&env.as_str()) {
                        return Err(format!("environment {env} not allowed in `{s}`"));
                    }
                    if cmd == "begin" {
                        envs.push(env);
                    } else if envs.pop().as_deref() != Some(env.as_str()) {
                        return Err(format!("\\end{{{env}}} does not match in `{s}`"));
                    }
                }
                i = j;
                continue;
            }
            '{' => depth += 1,
            '}' => {
                depth -= 1;
                if depth < 0 {
                    return Err(format!("unbalanced }} in `{s}`"));
                }
            }
            _ => {}
        }
        i += 1;
    }
    if depth != 0 {
        return Err(format!("unbalanced {{ in `{s}`"));
    }
    if let Some(e) = envs.pop() {
        return Err(format!("\\begin{{{e}}} not closed in `{s}`"));
    }
    Ok(())
}

/// Whether Markdown would read a line as something other than a paragraph line.
fn markdown_significant(line: &str) -> bool {
    let t = line.trim_start();
    let digits = t.chars().take_while(|c| c.is_ascii_digit()).count();
    line.starts_with("    ")
        || t.starts_with(['-', '+', '*', '>', '#', '|', '=', '_', '`', '~'])
        || (digits > 0 && t[digits..].starts_with(['.', ')']))
}

/// Checks the math of a Markdown page (see the module docs); fenced code blocks
/// and code spans are skipped. Inline math must not start or end with a space
/// (GitHub does not render `$ x$`) nor contain `|` on a table line.
pub fn check_markdown(md: &str) -> Result<(), String> {
    let (mut fence, mut block): (bool, Option<(usize, Vec<&str>)>) = (false, None);
    for (n, line) in md.lines().enumerate() {
        let at = |e: String| format!("line {}: {e}", n + 1);
        if line.trim_start().starts_with("```") {
            fence = !fence;
            continue;
        }
        if fence {
            continue;
        }
        if let Some((start, body)) = block.as_mut() {
            if line.trim() == "$$" {
                check_math(&body.join("\n")).map_err(|e| format!("line {}: {e}", *start + 1))?;
                block = None;
            } else if line.trim().is_empty() {
                return Err(at("blank line inside a $$ block".into()));
            } else if markdown_significant(line) {
                return Err(at(format!("Markdown would not leave `{line}` to the math")));
            } else if line.contains('$') {
                return Err(at("$ inside a $$ block".into()));
            } else {
                body.push(line);
            }
            continue;
        }
        if line.trim() == "$$" {
            block = Some((n, Vec::new()));
            continue;
        }
        // Outside code spans, `$…$` pairs.
        for (k, text) in line.split('`').enumerate() {
            if k % 2 == 1 {
                continue;
            }
            let parts: Vec<&str> = text.split('$').collect();
            if parts.len().is_multiple_of(2) {
                return Err(at(format!("unbalanced $ in `{line}`")));
            }
            for (k, m) in parts.iter().enumerate().skip(1).step_by(2) {
                // GitHub does not render `a$x$` or `$x$a`: math next to a word.
                let before = parts[k - 1].chars().last();
                let after = parts[k + 1].chars().next();
                if before.is_some_and(|c| !(c.is_whitespace() || "([".contains(c)))
                    || after.is_some_and(|c| !(c.is_whitespace() || ",.;:)]!?".contains(c)))
                {
                    return Err(at(format!("inline math `${m}$` next to a word")));
                }
                if m.is_empty() || m.starts_with(' ') || m.ends_with(' ') {
                    return Err(at(format!("inline math `${m}$` empty or space-padded")));
                }
                if line.trim_start().starts_with('|') && m.contains('|') {
                    return Err(at(format!("`|` in inline math on a table line: `${m}$`")));
                }
                check_math(m).map_err(at)?;
            }
        }
        if line.split('`').count().is_multiple_of(2) {
            return Err(at(format!("unbalanced ` in `{line}`")));
        }
    }
    match block {
        Some((start, _)) => Err(format!("line {}: $$ block not closed", start + 1)),
        None => Ok(()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::exact::Var;

    fn r(p: i128, q: i128) -> Rational {
        Rational::new(p, q)
    }

    fn sqrt(n: i128) -> Num {
        Num::sqrt_rat(Rational::int(n))
    }

    #[test]
    fn rationals_and_field_elements() {
        assert_eq!(rational(r(1, 2)), "\\frac{1}{2}");
        assert_eq!(rational(r(-1, 24)), "-\\frac{1}{24}");
        assert_eq!(rational(Rational::int(-3)), "-3");
        assert_eq!(rational(Rational::ZERO), "0");
        assert_eq!(num(&sqrt(5).scale(r(1, 2))), "\\frac{\\sqrt{5}}{2}");
        assert_eq!(num(&(Num::i() * sqrt(5)).scale(r(-2, 1))), "-2i\\sqrt{5}");
        assert_eq!(
            num(&(Num::i() * sqrt(30)).scale(r(1, 4))),
            "\\frac{i\\sqrt{30}}{4}"
        );
        assert_eq!(num(&-Num::i()), "-i");
        assert_eq!(num(&(Num::int(1) + Num::i())), "1 + i");
        // √(1/2) = √2/2; radicands in increasing order, real before imaginary.
        let x = Num::sqrt_rat(r(1, 2)) + (Num::i() * sqrt(3)).scale(r(-1, 3)) + Num::int(2);
        assert_eq!(num(&x), "2 + \\frac{\\sqrt{2}}{2} - \\frac{i\\sqrt{3}}{3}");
        assert_eq!(num(&Num::zero()), "0");
    }

    #[test]
    fn variables_powers_and_polynomials() {
        assert_eq!(var_name("q0"), "q_0");
        assert_eq!(var_name("F21"), "F_{21}");
        assert_eq!(var_name("r10"), "r_{10}");
        assert_eq!(var_name("ux"), "u_x");
        assert_eq!(var_name("rho"), "\\rho");
        assert_eq!(var_name("phi"), "\\varphi");
        assert_eq!(var_name("C"), "C");
        // (q0 + i q3)² = q0² + 2i q0 q3 − q3²; Display order: the larger q0 power first.
        let ra = &Poly::var("q0") + &Poly::var("q3").scale(&Num::i());
        assert_eq!(poly(&ra.pow(2)), "q_0^{2} + 2i q_0 q_3 - q_3^{2}");
        // (√5/2) C⁴ u⁻² and −F01, the constant 1 + √2, a two-term coefficient.
        let y = (&Poly::var("C").pow(4) * &Poly::var_pow(Var::named("u"), -2))
            .scale(&sqrt(5).scale(r(1, 2)));
        assert_eq!(poly(&y), "\\frac{\\sqrt{5}}{2} C^{4} u^{-2}");
        assert_eq!(poly(&-Poly::var("F01")), "-F_{01}");
        assert_eq!(
            poly(&Poly::constant(Num::int(1) + sqrt(2))),
            "1 + \\sqrt{2}"
        );
        let z = Poly::var("u").scale(&(Num::int(1) + Num::i()));
        assert_eq!(poly(&z), "\\left(1 + i\\right) u");
        assert_eq!(poly(&Poly::zero()), "0");
        let m = [[Num::frac(1, 8), Num::zero()], [Num::zero(), -Num::i()]];
        assert_eq!(
            matrix(&m),
            "\\begin{pmatrix} \\frac{1}{8} & 0 \\\\ 0 & -i \\end{pmatrix}"
        );
    }

    #[test]
    fn long_sums_break_over_aligned_lines() {
        let t = |neg, b: &str| (neg, b.to_string());
        let rows = vec![
            (
                "A".to_string(),
                vec![t(false, "a"), t(true, "b"), t(true, "c"), t(false, "d")],
            ),
            (
                "B".to_string(),
                vec![t(false, "e"), t(false, "f"), t(true, "g")],
            ),
            ("C".to_string(), vec![]),
        ];
        assert_eq!(
            aligned(&rows, 2),
            "\\begin{aligned}\n\
             A &= a - b \\\\\n\
             &\\quad {} - c + d \\\\\n\
             B &= e + f \\\\\n\
             &\\quad {} - g \\\\\n\
             C &= 0\n\
             \\end{aligned}"
        );
        check_markdown(&display(&aligned(&rows, 2))).unwrap();
    }

    #[test]
    fn the_markdown_check_refuses_broken_math() {
        let good = "text $x^{2}$, ${}_ 2Y_{2m}$ and `$ not math` here\n\n$$\n\\begin{aligned} a \\\\ b \\end{aligned}\n$$\n";
        check_markdown(good).unwrap();
        for (bad, why) in [
            ("$\\frac{1}{2$\n", "unbalanced {"),
            ("$\\frac{1}}{2}$\n", "unbalanced }"),
            ("$\\dfrac{1}{2}$\n", "unknown command \\dfrac"),
            ("a $x$ b $y\n", "unbalanced $"),
            ("$ x$\n", "space-padded"),
            ("| $\\vert x$ |\n", "unknown command \\vert"),
            ("| $a|b$ |\n", "`|` in inline math"),
            ("$$\nx\n\ny\n$$\n", "blank line"),
            ("$$\n- x\n$$\n", "Markdown would not leave"),
            ("$$\n\\begin{aligned} x\n$$\n", "not closed"),
            (
                "$$\n\\begin{align} x \\end{align}\n$$\n",
                "environment align",
            ),
            ("$$\nx\n", "$$ block not closed"),
            ("$a\\,b$\n", "Markdown may eat"),
            ("$a \\\\ b$\n", "Markdown may eat"),
            ("${}_2Y$\n", "`_` after a non-alphanumeric"),
            ("a$x$ b\n", "next to a word"),
            ("a $x$b\n", "next to a word"),
        ] {
            let e = check_markdown(bad).expect_err(bad);
            assert!(e.contains(why), "{bad:?}: {e}");
        }
    }
}
