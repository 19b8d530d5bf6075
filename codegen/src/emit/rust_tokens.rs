//! The Rust token printer: a [`KernelProgram`] becomes one `#[inline]` function over
//! plain arrays (no dependency in the emitted code), as `quote` tokens (what the
//! `s2l2-macros` proc-macro expands to; `emit/rust.rs` lays them out as source text).

use crate::derive::Form;
use crate::exact::decimal;
use crate::ir::{Const, Node, Step};
use crate::kernels::{Kernel, KernelProgram};
use crate::table::Shape;
use crate::Precision;
use proc_macro2::{Literal, TokenStream};
use quote::{format_ident, quote};

/// Significant digits of emitted literals (parsed with correct rounding by rustc).
pub const LITERAL_DIGITS: usize = 40;

/// The literal text of a constant, e.g. `6.3078313050504001206…e-1`.
pub fn const_text(c: &Const) -> String {
    decimal::literal(c.c, c.b, c.inv_sqrt_pi as u32, LITERAL_DIGITS)
}

fn literal(c: &Const, p: Precision) -> TokenStream {
    let text = format!("{}_{}", const_text(c), p.name());
    let neg = text.starts_with('-');
    let lit: Literal = text
        .trim_start_matches('-')
        .parse()
        .expect("valid float literal");
    if neg {
        quote!((-#lit))
    } else {
        quote!(#lit)
    }
}

/// The documentation of a kernel function in a precision (shared by every
/// language's printer), its proved rounding-error bound included ([`bound_doc`]).
pub fn doc(kp: &KernelProgram, p: Precision) -> String {
    let what = match kp.kernel {
        Kernel::Sh2 => "Spin-2 spherical harmonics ₂Y₂ₘ(F), m = −2…2, as `[re, im]` pairs.",
        Kernel::WignerD2 => "Wigner D²_{m′m}(R) (Wikipedia/Sakurai convention), rows m′ = −2…2, columns m = −2…2, as `[re, im]` pairs.",
        Kernel::Encode => "S2L2 encode (Eq. 8): the Stokes vector `s = [s0, s1, s2, s3]` given in the frame F → \
             `r = [r0, …, r11]` with `r0 = s0`, `r_{2m+5} + i r_{2m+6} = √(4π/5) conj(₂Y₂ₘ(F)) (s1 + i s2)`, `r11 = s3`.",
        Kernel::Decode => "S2L2 decode (Eq. 9): `r = [r0, …, r11]` → the Stokes vector `[s0, s1, s2, s3]` in the frame F, \
             `s1 + i s2 = √(4π/5) Σ_m ₂Y₂ₘ(F) (r_{2m+5} + i r_{2m+6})`.",
        Kernel::Frame if Form::SQRT_FIELDS.contains(&kp.form) => {
            "The frame field's frame F(ω) as its columns `[x̂, ŷ, ω̂]`, with ω̂ the input ω (exact); ω is not normalized."
        }
        Kernel::Frame => "The frame field's frame F(ω) as its columns `[x̂, ŷ, ω̂]`: x̂ and ŷ are the first two \
             columns of R(q(ω))/(q·q), ω̂ is the input ω (exact). For a unit ω this is the field's frame (proved modulo \
             x² + y² + z² = 1); ω is not normalized.",
    };
    let input = match kp.form {
        Form::ThetaPhi => "Input: θ, φ (the θφ frame field F = R_z(φ) R_y(θ), i.e. ψ = 0).",
        Form::Euler => "Input: ZYZ Euler angles φ, θ, ψ with F = R_z(φ) R_y(θ) R_z(ψ).",
        Form::Quaternion => {
            "Input: a quaternion `[q0, q1, q2, q3]` (scalar first), F = R(q/|q|): any non-zero \
             finite q is accepted and the result is that of q/|q| (q and −q agree); q = 0 gives NaN."
        }
        Form::Upper => {
            "Input: a unit direction ω = (x, y, z) with z ≥ +0, for the geodesic field (Eq. 1c) and \
             Duff's (Mitsuba's) field, which agree there: internally the quaternion (1 + z, −y, x, 0), \
             so the kernel is trig- and sqrt-free."
        }
        Form::GeodesicLower => {
            "Input: a unit direction ω = (x, y, z) with z ≤ −0, for the geodesic field: internally the \
             quaternion (x² + y², −y(1 − z), x(1 − z), 0); trig- and sqrt-free; NaN at the south pole \
             (z = −1), the field's singular point."
        }
        Form::DuffLower => {
            "Input: a unit direction ω = (x, y, z) with z ≤ −0 and Duff's (Mitsuba's) frame field \
             (Eq. 36): internally the quaternion (−y, 1 − z, 0, x); trig- and sqrt-free."
        }
        Form::Matrix => {
            "Input: the columns `[x̂, ŷ, ω̂]` of F. The result is a quadratic form in the entries, exact \
             for a rotation matrix; a non-orthonormal input is not projected."
        }
        Form::ThetaPhiField => {
            "Input: a unit direction ω = (x, y, z); the θφ field (Eq. 1a) F = R_z(φ) R_y(θ): with \
             ρ = √(x² + y²), x̂ = (z x/ρ, z y/ρ, −ρ), ŷ = (−y/ρ, x/ρ, 0). NaN at the poles (ρ = 0), \
             the field's singular set (s2l2::FrameField returns the limit along φ = 0 there)."
        }
        Form::PhiThetaField => {
            "Input: a unit direction ω; the φθ field (Eq. 1b, 37) F = R_z(φ) R_y(θ) R_z(π/2): the θφ \
             frame's (ŷ, −x̂). NaN at the poles, the field's singular set."
        }
        Form::Perspective => {
            "Input: a unit direction ω and an up vector u (any length); the Mitsuba-perspective field \
             (Eq. 33): x̂ = (u × ω)/|u × ω|, ŷ = ω × x̂. NaN where ω ∥ u, the field's singular set. The \
             cube-map field (Eq. 34) is this field with u = −ŷ_g on the +z face, +ŷ_g on the −z face \
             and ẑ_g on the side faces."
        }
    };
    let ops = kp.program.op_counts();
    format!(
        " {what}\n\n {input}\n\n Emitted by s2l2-codegen from the derivation in docs/derivations.md; the program \
         was proved equal to it exactly. Live operations: {} add/sub, {} mul, {} neg, {} div, {} sin_cos.\n\n {}",
        ops.add,
        ops.mul,
        ops.neg,
        ops.div,
        ops.sincos,
        bound_doc(kp, p)
    )
}

/// The paragraph on a kernel's rounding error in a precision: its domain, the
/// generator's bound and the Gappa-certified one (largest over the outputs,
/// absolute and in ulps of the output scale, rounded up), read from the committed
/// tables ([`crate::bound::table::Shown`]; nothing is computed here), or why it
/// has none.
pub fn bound_doc(kp: &KernelProgram, p: Precision) -> String {
    use crate::bound::table::{up_fixed, up_sci, Shown};
    if let Some(why) = crate::bound::unbounded_reason(kp.kernel, kp.form) {
        return format!(
            "Rounding error: no proved bound ({why}); measured errors: docs/accuracy.md."
        );
    }
    let mut domain = crate::bound::domain::of(kp)
        .map(|d| d.text)
        .unwrap_or_default();
    if crate::bound::domain::uses_sin_cos(kp.form) {
        domain = format!("{domain}; {}", crate::bound::domain::sin_cos_text(p));
    }
    match Shown::of(kp.kernel, kp.form, p) {
        Ok(Some(s)) => {
            format!(
            "Rounding error (proved, docs/bounds.md): for `{domain}`, inputs taken as exact {p} \
             numbers and every operation rounded to nearest, each output is within {} ({} ulps of \
             the output scale) of the exact value (the generator's bound); Gappa certifies {} ({} \
             ulps), docs/gappa.md.{} No bound outside this domain.",
            up_sci(s.generator),
            up_fixed(s.generator_ulps()),
            up_sci(s.certified),
            up_fixed(s.certified_ulps()),
            match (s.scaled, s.scaled_ulps(), s.scaled_certified, s.scaled_certified_ulps()) {
                (Some(k), Some(ku), Some(c), Some(cu)) => format!(
                    " Everywhere on the domain each output is also within {} ({} ulps) divided \
                     by |u x w| (the generator's bound, per power of two of |u x w|^2); Gappa \
                     certifies {} ({} ulps) divided by |u x w|.",
                    up_sci(k),
                    up_fixed(ku),
                    up_sci(c),
                    up_fixed(cu)
                ),
                _ => String::new(),
            },
            p = p.name()
        )
        }
        Ok(None) => "Rounding error: no proved bound; measured errors: docs/accuracy.md.".into(),
        Err(e) => format!("Rounding error: the committed bound table is stale ({e})."),
    }
}

/// How an emitted function is marked for inlining.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Inline {
    /// `#[inline]` (the default: the scalar API and user crates).
    #[default]
    Hint,
    /// `#[inline(always)]`: for batch loops, so that the same kernel is compiled
    /// inside each `#[target_feature]` clone of the loop (see `s2l2::batch`).
    Always,
}

/// How an emitted function hands over its outputs.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Output {
    /// Returns them as the table's output array (the default).
    #[default]
    Return,
    /// Takes a last parameter `out: &mut impl FnMut(usize, T)` and calls
    /// `out(k, value)` for each output, `k` its index in the flattened output
    /// array (row-major), as soon as the value is computed
    /// ([`crate::ir::Program::schedule`]): a loop that stores each value there keeps
    /// it in a register only until then, instead of to the end of the program.
    Sink,
}

/// How an emitted function is dressed, beyond its body.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct Style {
    /// The inlining attribute.
    pub inline: Inline,
    /// How the outputs are handed over.
    pub output: Output,
    /// A module path through which the function's doc example calls it
    /// (see [`crate::examples`]); `None`: no example.
    pub examples: Option<String>,
}

/// The function tokens of one kernel, marked `#[inline]`, without an example.
pub fn function(kp: &KernelProgram, p: Precision, math: Option<&TokenStream>) -> TokenStream {
    function_styled(kp, p, math, &Style::default())
}

/// The function tokens of one kernel in the given [`Style`]; apart from the
/// inlining attribute and the doc example the tokens are those of [`function`].
pub fn function_styled(
    kp: &KernelProgram,
    p: Precision,
    math: Option<&TokenStream>,
    style: &Style,
) -> TokenStream {
    let t = format_ident!("{}", p.name());
    let name = format_ident!("{}", kp.fn_name());
    let prog = &kp.program;
    let live = prog.live();
    let used_input = |i: usize| {
        prog.nodes.iter().zip(&live).any(|(n, l)| {
            *l && matches!(n, Node::Input(k) | Node::SinCos { input: k, .. } if *k == i)
        })
    };
    let id = |i: usize| format_ident!("t{}", i);
    let inp = |i: usize| {
        if used_input(i) {
            let n = format_ident!("{}", prog.inputs[i]);
            quote!(#n)
        } else {
            let n = format_ident!("_{}", prog.inputs[i]);
            quote!(#n)
        }
    };
    // The table's parameters: scalars by name, arrays destructured into their
    // inputs, a frame's columns as `cols[c][r] = F_rc` (input `3r + c`).
    let mut params = Vec::new();
    let mut destructure = Vec::new();
    let mut first = 0;
    for q in crate::emit::params(kp) {
        let name = format_ident!("{}", q.name);
        let ty = rust_type(q.shape, &t);
        params.push(quote!(#name: #ty));
        match q.shape {
            Shape::Scalar => {}
            Shape::Array(n) => {
                let xs: Vec<_> = (first..first + n).map(inp).collect();
                destructure.push(quote!(let [#(#xs),*] = #name;));
            }
            Shape::Columns => {
                let cols: Vec<TokenStream> = (0..3)
                    .map(|c| {
                        let rows: Vec<_> = (0..3).map(|r| inp(first + 3 * r + c)).collect();
                        quote!([#(#rows),*])
                    })
                    .collect();
                destructure.push(quote!(let [#(#cols),*] = #name;));
            }
            shape => unreachable!("{shape:?} is not an input shape"),
        }
        first += q.shape.len();
    }
    let params = quote!(#(#params),*);
    let destructure = quote!(#(#destructure)*);
    let steps: Vec<Step> = match style.output {
        Output::Return => (0..prog.nodes.len())
            .filter(|&i| live[i])
            .map(Step::Node)
            .collect(),
        Output::Sink => prog.schedule(),
    };
    let mut body = Vec::new();
    for step in steps {
        let i = match step {
            Step::Node(i) => i,
            Step::Output(k) => {
                let (v, k) = (id(prog.outputs[k]), Literal::usize_unsuffixed(k));
                body.push(quote!(out(#k, #v);));
                continue;
            }
        };
        let n = &prog.nodes[i];
        let v = id(i);
        let e = match n {
            Node::Input(k) => {
                let x = format_ident!("{}", prog.inputs[*k]);
                quote!(#x)
            }
            Node::Const(c) => literal(c, p),
            Node::Add(a, b) => {
                let (a, b) = (id(*a), id(*b));
                quote!(#a + #b)
            }
            Node::Sub(a, b) => {
                let (a, b) = (id(*a), id(*b));
                quote!(#a - #b)
            }
            Node::Mul(a, b) => {
                let (a, b) = (id(*a), id(*b));
                quote!(#a * #b)
            }
            Node::Neg(a) => {
                let a = id(*a);
                quote!(-#a)
            }
            Node::Recip(a) => {
                let a = id(*a);
                let one = Literal::f64_unsuffixed(1.0);
                quote!(#one / #a)
            }
            Node::Sqrt(a) => {
                let a = id(*a);
                match math {
                    Some(m) => quote!(#m::sqrt(#a)),
                    None => quote!(#t::sqrt(#a)),
                }
            }
            Node::SinCos { input, half } => {
                let x = format_ident!("{}", prog.inputs[*input]);
                let arg = if *half {
                    let h = Literal::f64_unsuffixed(0.5);
                    quote!(#x * #h)
                } else {
                    quote!(#x)
                };
                match math {
                    Some(m) => quote!(#m::sin_cos(#arg)),
                    None => quote!(#t::sin_cos(#arg)),
                }
            }
            Node::Sin(a) => {
                let a = id(*a);
                quote!(#a.0)
            }
            Node::Cos(a) => {
                let a = id(*a);
                quote!(#a.1)
            }
        };
        body.push(quote!(let #v = #e;));
    }
    let mut doc = doc(kp, p);
    if let Some(path) = &style.examples {
        doc.push_str(&crate::examples::example(kp, p, path));
    }
    let inline = match style.inline {
        Inline::Hint => quote!(#[inline]),
        Inline::Always => quote!(#[inline(always)]),
    };
    match style.output {
        Output::Return => {
            let outs: Vec<TokenStream> = prog
                .outputs
                .iter()
                .map(|&o| {
                    let v = id(o);
                    quote!(#v)
                })
                .collect();
            let output = crate::emit::entry(kp).output();
            let (ret, value) = (rust_type(output, &t), nested(&output.dims(), &outs));
            quote! {
                #[doc = #doc]
                #inline
                #[must_use]
                #[allow(clippy::excessive_precision, clippy::unreadable_literal, clippy::neg_multiply, clippy::let_and_return)]
                pub fn #name(#params) -> #ret {
                    #destructure
                    #(#body)*
                    #value
                }
            }
        }
        Output::Sink => {
            doc.push_str(SINK_DOC);
            quote! {
                #[doc = #doc]
                #inline
                #[allow(clippy::excessive_precision, clippy::unreadable_literal, clippy::neg_multiply)]
                pub fn #name(#params, out: &mut impl FnMut(usize, #t)) {
                    #destructure
                    #(#body)*
                }
            }
        }
    }
}

/// The paragraph that [`Output::Sink`] adds to a function's documentation.
const SINK_DOC: &str = "\n\n Output: each value `v` of the flattened (row-major) output array, at \
     its index `k`, as `out(k, v)`, as soon as it is computed.";

/// The Rust type of a layout over the scalar type `t`: `t`, `[t; n]`, `[[t; 3]; 3]`, …
fn rust_type(shape: Shape, t: &proc_macro2::Ident) -> TokenStream {
    shape.dims().iter().rev().fold(quote!(#t), |inner, &d| {
        let d = Literal::usize_unsuffixed(d);
        quote!([#inner; #d])
    })
}

/// The flat values `xs` as nested arrays of dimensions `dims` (row-major).
fn nested(dims: &[usize], xs: &[TokenStream]) -> TokenStream {
    match dims.split_first() {
        None => xs[0].clone(),
        Some((_, inner)) => {
            let step = inner.iter().product::<usize>();
            let parts: Vec<TokenStream> = xs.chunks(step).map(|c| nested(inner, c)).collect();
            quote!([#(#parts),*])
        }
    }
}
