//! Rust: the `s2l2-macros` printer ([`super::rust_tokens::function`]), whose
//! tokens are laid out as source text by a small formatter (one statement per
//! line, `///` doc comments).

use crate::kernels::KernelProgram;
use crate::Precision;
use proc_macro2::{Delimiter, Spacing, TokenStream, TokenTree};
use std::collections::BTreeMap;

/// The template fields of one function: `code` (the formatted item).
pub(crate) fn function(kp: &KernelProgram, p: Precision) -> BTreeMap<&'static str, tera::Value> {
    let ts = super::rust_tokens::function(kp, p, None);
    let mut m = BTreeMap::new();
    m.insert("code", format_items(ts).trim_end().to_string().into());
    m
}

/// Lays out items: attributes on their own lines (`#[doc = "…"]` as `///`
/// lines), brace blocks with one statement per line.
pub fn format_items(ts: TokenStream) -> String {
    let toks: Vec<TokenTree> = ts.into_iter().collect();
    let mut out = String::new();
    let mut line: Vec<TokenTree> = Vec::new();
    let mut i = 0;
    while i < toks.len() {
        match (&toks[i], toks.get(i + 1)) {
            (TokenTree::Punct(p), Some(TokenTree::Group(g)))
                if p.as_char() == '#' && g.delimiter() == Delimiter::Bracket && line.is_empty() =>
            {
                match doc_text(&g.stream()) {
                    Some(text) => {
                        for l in text.split('\n') {
                            let lines = super::wrap(l, 92);
                            if lines.is_empty() {
                                out.push_str("///\n");
                            }
                            for w in lines {
                                out.push_str(&format!("/// {w}\n"));
                            }
                        }
                    }
                    None => {
                        out.push('#');
                        out.push_str(&inline(&[toks[i + 1].clone()]));
                        out.push('\n');
                    }
                }
                i += 2;
            }
            (TokenTree::Group(g), _) if g.delimiter() == Delimiter::Brace => {
                out.push_str(&inline(&line));
                out.push_str(" {\n");
                out.push_str(&block(g.stream(), 1));
                out.push_str("}\n\n");
                line.clear();
                i += 1;
            }
            (t, _) => {
                line.push(t.clone());
                i += 1;
            }
        }
    }
    if !line.is_empty() {
        out.push_str(&inline(&line));
        out.push('\n');
    }
    out
}

/// The text of a `doc = "…"` attribute.
fn doc_text(ts: &TokenStream) -> Option<String> {
    let toks: Vec<TokenTree> = ts.clone().into_iter().collect();
    match toks.as_slice() {
        [TokenTree::Ident(i), TokenTree::Punct(p), TokenTree::Literal(l)]
            if i == "doc" && p.as_char() == '=' =>
        {
            unescape(&l.to_string())
        }
        _ => None,
    }
}

/// The value of a plain string literal (`"…"` with `\"`, `\\`, `\n`, `\t`,
/// `\'`, `\0`, `\u{…}` escapes).
fn unescape(lit: &str) -> Option<String> {
    let s = lit.strip_prefix('"')?.strip_suffix('"')?;
    let mut out = String::new();
    let mut it = s.chars();
    while let Some(c) = it.next() {
        if c != '\\' {
            out.push(c);
            continue;
        }
        match it.next()? {
            'n' => out.push('\n'),
            't' => out.push('\t'),
            'r' => out.push('\r'),
            '0' => out.push('\0'),
            '\\' => out.push('\\'),
            '"' => out.push('"'),
            '\'' => out.push('\''),
            'u' => {
                if it.next()? != '{' {
                    return None;
                }
                let hex: String = it.by_ref().take_while(|&c| c != '}').collect();
                out.push(char::from_u32(u32::from_str_radix(&hex, 16).ok()?)?);
            }
            _ => return None,
        }
    }
    Some(out)
}

/// A block's statements, one per line, split at top-level `;`.
fn block(ts: TokenStream, depth: usize) -> String {
    let indent = "    ".repeat(depth);
    let mut out = String::new();
    let mut stmt: Vec<TokenTree> = Vec::new();
    for t in ts {
        if matches!(&t, TokenTree::Punct(p) if p.as_char() == ';') {
            unwrap_negative_literal(&mut stmt);
            out.push_str(&format!("{indent}{};\n", inline(&stmt)));
            stmt.clear();
        } else {
            stmt.push(t);
        }
    }
    if !stmt.is_empty() {
        out.push_str(&format!("{indent}{}\n", inline(&stmt)));
    }
    out
}

/// `let t = (-1.0);` → `let t = -1.0;` (the parentheses that the printer puts
/// around a negative literal token are needed in expressions, not here).
fn unwrap_negative_literal(stmt: &mut Vec<TokenTree>) {
    if let [TokenTree::Ident(l), TokenTree::Ident(_), TokenTree::Punct(eq), TokenTree::Group(g)] =
        stmt.as_slice()
    {
        let inner: Vec<TokenTree> = g.stream().into_iter().collect();
        if l == "let"
            && eq.as_char() == '='
            && g.delimiter() == Delimiter::Parenthesis
            && matches!(inner.as_slice(), [TokenTree::Punct(m), TokenTree::Literal(_)] if m.as_char() == '-')
        {
            stmt.pop();
            stmt.extend(inner);
        }
    }
}

fn is_keyword(s: &str) -> bool {
    matches!(
        s,
        "let" | "in" | "if" | "return" | "mut" | "match" | "as" | "pub" | "fn"
    )
}

/// Tokens on one line with conventional spacing.
fn inline(toks: &[TokenTree]) -> String {
    let mut out = String::new();
    // What the previous token was, for spacing.
    #[derive(PartialEq, Clone, Copy)]
    enum Prev {
        Start,
        Word,
        Keyword,
        /// A punctuation character; `joint` when glued to the next one.
        Punct(char, bool),
        /// The second `:` of `::`.
        PathSep,
        Group,
    }
    let mut prev = Prev::Start;
    // Whether the previous punctuation was a unary minus (`-` after an operator).
    let mut unary = false;
    for t in toks {
        // No space after an opening, a path separator, `.`, `#`, a joint
        // punctuation or a unary minus.
        let glued = matches!(
            prev,
            Prev::Start
                | Prev::PathSep
                | Prev::Punct('.', _)
                | Prev::Punct('#', _)
                | Prev::Punct(_, true)
        ) || (matches!(prev, Prev::Punct('-', _)) && unary);
        let (space, next) = match t {
            TokenTree::Ident(i) => {
                let kind = if is_keyword(&i.to_string()) {
                    Prev::Keyword
                } else {
                    Prev::Word
                };
                (!glued, kind)
            }
            TokenTree::Literal(_) => (!glued, Prev::Word),
            TokenTree::Punct(p) => {
                let c = p.as_char();
                let joint = p.spacing() == Spacing::Joint;
                let glued_before = matches!(prev, Prev::Punct(_, true));
                let space = match c {
                    ',' | ';' | '.' | ':' => false,
                    _ => !matches!(prev, Prev::Start | Prev::PathSep) && !glued_before,
                };
                let next = if c == ':' && prev == Prev::Punct(':', true) {
                    Prev::PathSep
                } else {
                    Prev::Punct(c, joint)
                };
                if c == '-' {
                    unary = matches!(prev, Prev::Start | Prev::Punct(..) | Prev::Keyword);
                }
                (space, next)
            }
            TokenTree::Group(g) => {
                let space = match g.delimiter() {
                    // Calls and indexing: no space after a name.
                    Delimiter::Parenthesis | Delimiter::Bracket => !(glued || prev == Prev::Word),
                    _ => prev != Prev::Start,
                };
                (space, Prev::Group)
            }
        };
        if space {
            out.push(' ');
        }
        match t {
            TokenTree::Group(g) => {
                let inner: Vec<TokenTree> = g.stream().into_iter().collect();
                let (o, c) = match g.delimiter() {
                    Delimiter::Parenthesis => ("(", ")"),
                    Delimiter::Bracket => ("[", "]"),
                    Delimiter::Brace => ("{ ", " }"),
                    Delimiter::None => ("", ""),
                };
                out.push_str(o);
                out.push_str(&inline(&inner));
                out.push_str(c);
            }
            t => out.push_str(&t.to_string()),
        }
        prev = next;
    }
    out
}
