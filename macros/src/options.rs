//! Parsing of the `kernels!` options into an [`s2l2_codegen::Request`].
//!
//! Grammar (comma separated, any order):
//! `precision = f32 | f64` (required), `KERNEL(FORM, …)` once per kernel
//! (at least one; a bare `KERNEL` is every form of it, and `all` every kernel in
//! every form of the generator's table), `math = path::to::module` (optional), `inline = always`
//! (optional: `#[inline(always)]` instead of `#[inline]`, for batch loops),
//! `examples = path::to::module` (optional: each function's docs get a
//! doctest calling it as `path::to::module::NAME`; a `decode` form needs the
//! same `encode` form, which its example round-trips through), `output = sink`
//! (optional: each function takes a last parameter `out: &mut impl FnMut(usize, T)`
//! and hands each output to it as soon as it is computed, instead of returning
//! them; not with `examples`).

use proc_macro2::{Span, TokenStream};
use s2l2_codegen::emit::rust_tokens::{Inline, Output, Style};
use s2l2_codegen::{Form, Kernel, Precision, Request};
use syn::parse::{Parse, ParseStream};
use syn::punctuated::Punctuated;
use syn::{parenthesized, Ident, Path, Token};

enum Item {
    Precision(Ident),
    Math(Path),
    Inline(Ident),
    Output(Ident),
    Examples(Path),
    Kernel(Ident, Vec<Ident>, Span),
    /// A bare `KERNEL` (every form) or `all` (every kernel).
    Bare(Ident),
}

impl Parse for Item {
    fn parse(input: ParseStream<'_>) -> syn::Result<Item> {
        let key: Ident = input.parse()?;
        if input.peek(Token![=]) {
            input.parse::<Token![=]>()?;
            return match key.to_string().as_str() {
                "precision" => Ok(Item::Precision(input.parse()?)),
                "math" => Ok(Item::Math(input.parse()?)),
                "inline" => Ok(Item::Inline(input.parse()?)),
                "output" => Ok(Item::Output(input.parse()?)),
                "examples" => Ok(Item::Examples(input.parse()?)),
                other => Err(syn::Error::new(
                    key.span(),
                    format!(
                        "unknown option `{other}`; expected `precision = f32|f64`, `math = path`, `inline = always`, `output = sink` or `examples = path`"
                    ),
                )),
            };
        }
        if input.peek(syn::token::Paren) {
            let content;
            let paren = parenthesized!(content in input);
            let forms: Punctuated<Ident, Token![,]> =
                content.parse_terminated(Ident::parse, Token![,])?;
            return Ok(Item::Kernel(
                key,
                forms.into_iter().collect(),
                paren.span.join(),
            ));
        }
        if input.is_empty() || input.peek(Token![,]) {
            return Ok(Item::Bare(key));
        }
        Err(syn::Error::new(
            key.span(),
            format!("expected `{key} = …` or `{key}(form, …)`"),
        ))
    }
}

fn names<T: Copy>(all: &[T], f: fn(T) -> &'static str) -> String {
    all.iter().map(|&x| f(x)).collect::<Vec<_>>().join(", ")
}

/// The parsed macro input.
#[derive(Debug)]
pub struct Parsed {
    /// What to emit.
    pub request: Request,
    /// The inlining attribute and doc examples of the emitted functions.
    pub style: Style,
}

/// Parses the macro input.
pub fn parse(tokens: TokenStream) -> syn::Result<Parsed> {
    let items =
        syn::parse::Parser::parse2(Punctuated::<Item, Token![,]>::parse_terminated, tokens)?;
    let mut precision = None;
    let mut math = None;
    let mut inline = None;
    let mut output = None;
    let mut examples: Option<Path> = None;
    let mut kernels: Vec<(Kernel, Vec<Form>)> = Vec::new();
    for item in items {
        match item {
            Item::Precision(id) => {
                if precision.is_some() {
                    return Err(syn::Error::new(id.span(), "`precision` given twice"));
                }
                precision = Some(match id.to_string().as_str() {
                    "f32" => Precision::F32,
                    "f64" => Precision::F64,
                    other => {
                        return Err(syn::Error::new(
                            id.span(),
                            format!("unknown precision `{other}`; expected `f32` or `f64`"),
                        ))
                    }
                });
            }
            Item::Math(p) => {
                if math.is_some() {
                    return Err(syn::Error::new_spanned(p, "`math` given twice"));
                }
                math = Some(quote::ToTokens::to_token_stream(&p));
            }
            Item::Inline(id) => {
                if inline.is_some() {
                    return Err(syn::Error::new(id.span(), "`inline` given twice"));
                }
                inline = Some(match id.to_string().as_str() {
                    "always" => Inline::Always,
                    "hint" => Inline::Hint,
                    other => {
                        return Err(syn::Error::new(
                            id.span(),
                            format!("unknown inline `{other}`; expected `always` or `hint`"),
                        ))
                    }
                });
            }
            Item::Output(id) => {
                if output.is_some() {
                    return Err(syn::Error::new(id.span(), "`output` given twice"));
                }
                output = Some(match id.to_string().as_str() {
                    "sink" => (Output::Sink, id.span()),
                    other => {
                        return Err(syn::Error::new(
                            id.span(),
                            format!("unknown output `{other}`; expected `sink` (returning the outputs is the default)"),
                        ))
                    }
                });
            }
            Item::Examples(p) => {
                if examples.is_some() {
                    return Err(syn::Error::new_spanned(p, "`examples` given twice"));
                }
                examples = Some(p);
            }
            Item::Bare(id) => {
                let name = id.to_string();
                let all: Vec<Kernel> = if name == "all" {
                    Kernel::ALL.to_vec()
                } else {
                    vec![Kernel::parse(&name).ok_or_else(|| {
                        syn::Error::new(
                            id.span(),
                            format!(
                                "unknown kernel `{name}`; expected `all` or one of: {}",
                                names(&Kernel::ALL, Kernel::name)
                            ),
                        )
                    })?]
                };
                for kernel in all {
                    if kernels.iter().any(|(k, _)| *k == kernel) {
                        return Err(syn::Error::new(
                            id.span(),
                            format!("kernel `{}` given twice", kernel.name()),
                        ));
                    }
                    kernels.push((kernel, kernel.forms().to_vec()));
                }
            }
            Item::Kernel(id, forms, span) => {
                let name = id.to_string();
                let kernel = Kernel::parse(&name).ok_or_else(|| {
                    syn::Error::new(
                        id.span(),
                        format!(
                            "unknown kernel `{name}`; expected one of: {}",
                            names(&Kernel::ALL, Kernel::name)
                        ),
                    )
                })?;
                if kernels.iter().any(|(k, _)| *k == kernel) {
                    return Err(syn::Error::new(
                        id.span(),
                        format!("kernel `{name}` given twice"),
                    ));
                }
                if forms.is_empty() {
                    return Err(syn::Error::new(
                        span,
                        format!(
                            "list at least one form of `{name}`: {}",
                            names(kernel.forms(), Form::name)
                        ),
                    ));
                }
                let mut fs = Vec::new();
                for f in forms {
                    let fname = f.to_string();
                    let form = Form::parse(&fname)
                        .filter(|x| kernel.forms().contains(x))
                        .ok_or_else(|| {
                            syn::Error::new(
                                f.span(),
                                format!(
                                    "kernel `{name}` has no form `{fname}`; available: {}",
                                    names(kernel.forms(), Form::name)
                                ),
                            )
                        })?;
                    if fs.contains(&form) {
                        return Err(syn::Error::new(
                            f.span(),
                            format!("form `{fname}` given twice"),
                        ));
                    }
                    fs.push(form);
                }
                kernels.push((kernel, fs));
            }
        }
    }
    let precision = precision.ok_or_else(|| {
        syn::Error::new(
            Span::call_site(),
            "missing `precision = f32` or `precision = f64`",
        )
    })?;
    if kernels.is_empty() {
        return Err(syn::Error::new(
            Span::call_site(),
            format!(
                "no kernel requested; add e.g. `sh2(quaternion)` (kernels: {})",
                names(&Kernel::ALL, Kernel::name)
            ),
        ));
    }
    if let Some(p) = &examples {
        for (k, forms) in &kernels {
            for &f in forms {
                let Some((k2, f2)) = s2l2_codegen::examples::needs(*k, f) else {
                    continue;
                };
                let has = |(k, fs): &(Kernel, Vec<Form>)| *k == k2 && fs.contains(&f2);
                if !kernels.iter().any(has) {
                    return Err(syn::Error::new_spanned(
                        p,
                        format!(
                            "the example of `{}({})` calls `{}_{}`: add `{}({})`",
                            k.name(),
                            f.name(),
                            k2.name(),
                            f2.name(),
                            k2.name(),
                            f2.name()
                        ),
                    ));
                }
            }
        }
    }
    if let (Some((Output::Sink, span)), Some(_)) = (output, &examples) {
        return Err(syn::Error::new(
            span,
            "`output = sink` functions return nothing, so they take no `examples`",
        ));
    }
    Ok(Parsed {
        request: Request {
            precision,
            kernels,
            math,
        },
        style: Style {
            inline: inline.unwrap_or_default(),
            output: output.map(|(o, _)| o).unwrap_or_default(),
            // A path's tokens print with spaces around `::`; the doc text has none.
            examples: examples.map(|p| {
                quote::ToTokens::to_token_stream(&p)
                    .to_string()
                    .replace(' ', "")
            }),
        },
    })
}
