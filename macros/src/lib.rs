//! # s2l2-macros
//!
//! A thin proc-macro front end of [`s2l2_codegen`]: `kernels!` parses its options,
//! asks the generator (which derives and exactly proves every formula the first
//! time it runs in a compiler process) and returns only the kernels asked for.
//! A failed proof becomes a `compile_error!`.
//!
//! ```ignore
//! s2l2_macros::kernels!(precision = f32, sh2(quaternion));
//! let y = sh2_quaternion([1.0, 0.0, 0.0, 0.0]); // [[f32; 2]; 5]
//! ```
//!
//! Options: `precision = f32 | f64` (required); one `KERNEL(FORM, …)` per kernel:
//!
//! | kernel | output | forms |
//! |---|---|---|
//! | `sh2` | ₂Y₂ₘ, m = −2…2, `[[T; 2]; 5]` | `theta_phi`, `euler`, `quaternion`, `matrix` |
//! | `wigner_d2` | D²_{m′m}, `[[[T; 2]; 5]; 5]` | `euler`, `quaternion`, `matrix` |
//! | `encode` | S2L2 `[T; 12]` from a frame and `s: [T; 4]` | the four above, and `upper`, `geodesic_lower`, `duff_lower` (a unit direction `w: [T; 3]` with the geodesic/Duff frame field, trig- and sqrt-free) |
//! | `decode` | Stokes `[T; 4]` from a frame and `r: [T; 12]` | as `encode` |
//! | `frame` | the frame `[x̂, ŷ, ω̂]`, `[[T; 3]; 3]`, of a unit direction `w` | `upper`, `geodesic_lower`, `duff_lower`, `theta_phi_field`, `phi_theta_field`, `perspective` (also `u: [T; 3]`, the up vector) |
//!
//! `math = path` names a module with `fn sin_cos<T>(x: T) -> (T, T)` (used by the
//! `theta_phi` and `euler` forms) and `fn sqrt<T>(x: T) -> T` (the `*_field` and
//! `perspective` frames) for `no_std` builds. `inline = always` marks
//! the functions `#[inline(always)]` instead of `#[inline]` (the runtime's batch
//! loops use it so that every `#[target_feature]` clone compiles the kernel in).
//! `output = sink` makes each function take a last parameter
//! `out: &mut impl FnMut(usize, T)` and call `out(k, value)` for each value of its
//! flattened output array as soon as the value is computed, instead of returning
//! the array (the batch loops store D²'s 50 outputs that way, so that they are not
//! all held in registers to the end of the item).
//! `examples = path` adds to each function's docs a doctest that calls it as
//! `path::NAME` and asserts an identity of its kernel (Σ|₂Y₂ₘ|² = 5/(4π),
//! unitarity of D², norm preservation of encode, decode ∘ encode = id, an
//! orthonormal right-handed frame); `s2l2::raw` uses it. A `decode` form then
//! needs the same `encode` form.

mod options;
mod table;

use proc_macro::TokenStream;

/// Emits the requested proved kernels as `pub fn` items (see the crate docs).
#[proc_macro]
pub fn kernels(input: TokenStream) -> TokenStream {
    expand(input.into()).into()
}

/// Calls a `macro_rules!` callback with the generator's kernel table, the one
/// list of kernels × forms that every consumer enumerates.
///
/// `for_each_kernel!(callback)` or `for_each_kernel!(callback, TOKENS…)` expands to
/// `callback! { [TOKENS…] ENTRY… }`, one `ENTRY` per kernel and form in the
/// generator's order (`sh2`, `wigner_d2`, `encode`, `decode`, `frame`):
///
/// ```text
/// {
///     kernel = sh2, form = theta_phi, name = sh2_theta_phi, soa = sh2_theta_phi_soa,
///     camel = Sh2ThetaPhi,
///     trig = angles,                      // `angles` (θφ, Euler: sin_cos) or `none`
///     frame_name = theta_phi,             // one name for all frame parameters
///     frame = [(theta: [scalar]) (phi: [scalar])], // the frame parameters
///     second = [],                        // `[(s: [array 4])]`, `[(r: [array 12])]`, `[(u: [array 3])]`
///     output_name = y,                    // y (₂Y₂ₘ), d (D²), r (S2L2), s (Stokes), f (frame)
///     output = [complex5],
///     lens = [2 0 10],                    // scalars of frame, second, output
///     summary = "₂Y₂ₘ (m = −2…2) of the θφ frames at (θ, φ).",
/// }
/// ```
///
/// Parameter names and shapes are those of the functions that `kernels!` emits.
/// Shapes: `[scalar]` is `T`, `[array N]` is `[T; N]`, `[columns]` is `[[T; 3]; 3]`,
/// `[complex5]` is `[[T; 2]; 5]`, `[complex5x5]` is `[[[T; 2]; 5]; 5]`; every shape is a
/// contiguous run of scalars. `soa` is the name of the struct-of-arrays variant
/// (the runtime's batch kernels).
#[proc_macro]
pub fn for_each_kernel(input: TokenStream) -> TokenStream {
    match syn::parse::<table::Input>(input) {
        Ok(i) => table::expand(i).into(),
        Err(e) => e.to_compile_error().into(),
    }
}

/// Calls a `macro_rules!` callback with the distinct arities of the kernel table:
/// `for_each_arity!(callback)` expands to `callback! { [] ARITY… }`, one
/// `{ name = soa_2_4_12, lens = [2 4 12], a = [a0 a1], b = [b0 b1 b2 b3], o = [o0 … o11], }`
/// per distinct (frame, second, output) scalar count, in table order (the runtime's
/// batch loops implement one struct-of-arrays loop per arity).
#[proc_macro]
pub fn for_each_arity(input: TokenStream) -> TokenStream {
    match syn::parse::<table::Input>(input) {
        Ok(i) => table::expand_arities(i).into(),
        Err(e) => e.to_compile_error().into(),
    }
}

fn expand(input: proc_macro2::TokenStream) -> proc_macro2::TokenStream {
    match options::parse(input) {
        Ok(parsed) => match emit(&parsed) {
            Ok(ts) => ts,
            Err(msg) => syn::Error::new(proc_macro2::Span::call_site(), msg).to_compile_error(),
        },
        Err(e) => e.to_compile_error(),
    }
}

fn emit(parsed: &options::Parsed) -> Result<proc_macro2::TokenStream, String> {
    let req = &parsed.request;
    if parsed.style == s2l2_codegen::emit::rust_tokens::Style::default() {
        return s2l2_codegen::emit_rust(req);
    }
    let v = s2l2_codegen::verified()?;
    let mut out = proc_macro2::TokenStream::new();
    for (k, forms) in &req.kernels {
        for &f in forms {
            let kp = v
                .kernel(*k, f)
                .ok_or_else(|| format!("kernel `{}` has no form `{}`", k.name(), f.name()))?;
            out.extend(s2l2_codegen::emit::rust_tokens::function_styled(
                kp,
                req.precision,
                req.math.as_ref(),
                &parsed.style,
            ));
        }
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;
    use quote::quote;
    use std::path::PathBuf;

    fn rustfmt(src: &str) -> String {
        use std::io::Write;
        let mut child = std::process::Command::new("rustfmt")
            .args(["--edition", "2021", "--emit", "stdout"])
            .stdin(std::process::Stdio::piped())
            .stdout(std::process::Stdio::piped())
            .spawn()
            .expect("rustfmt (part of the toolchain) runs");
        child
            .stdin
            .take()
            .unwrap()
            .write_all(src.as_bytes())
            .unwrap();
        let out = child.wait_with_output().unwrap();
        assert!(out.status.success(), "rustfmt failed");
        String::from_utf8(out.stdout).unwrap()
    }

    /// Compares an expansion with `tests/snapshots/NAME.rs`; `UPDATE_SNAPSHOTS=1` rewrites it.
    fn snapshot(name: &str, input: proc_macro2::TokenStream) {
        let got = rustfmt(&expand(input).to_string());
        let path = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
            .join("tests/snapshots")
            .join(format!("{name}.rs"));
        if std::env::var_os("UPDATE_SNAPSHOTS").is_some() {
            std::fs::write(&path, &got).unwrap();
        }
        let want = std::fs::read_to_string(&path).unwrap_or_default();
        assert!(
            got == want,
            "expansion of {name} differs from {}; rerun with UPDATE_SNAPSHOTS=1 after review",
            path.display()
        );
    }

    #[test]
    fn snapshot_sh2_quaternion_f32() {
        snapshot(
            "sh2_quaternion_f32",
            quote!(precision = f32, sh2(quaternion)),
        );
    }

    #[test]
    fn snapshot_sh2_theta_phi_f64_with_math_path() {
        snapshot(
            "sh2_theta_phi_f64",
            quote!(precision = f64, sh2(theta_phi), math = crate::math),
        );
    }

    #[test]
    fn snapshot_wigner_d2_matrix_f64() {
        snapshot(
            "wigner_d2_matrix_f64",
            quote!(precision = f64, wigner_d2(matrix)),
        );
    }

    #[test]
    fn inline_always_changes_only_the_attribute() {
        let hint = expand(quote!(precision = f32, encode(quaternion, upper))).to_string();
        let always = expand(quote!(
            precision = f32,
            encode(quaternion, upper),
            inline = always
        ))
        .to_string();
        assert_eq!(hint.matches("# [inline]").count(), 2);
        assert_eq!(always.matches("# [inline (always)]").count(), 2);
        assert_eq!(always.replace("# [inline (always)]", "# [inline]"), hint);
    }

    #[test]
    fn output_sink_hands_each_output_over_once() {
        let ret = expand(quote!(precision = f32, wigner_d2(quaternion))).to_string();
        let sink = expand(quote!(
            precision = f32,
            wigner_d2(quaternion),
            output = sink
        ))
        .to_string();
        assert!(ret.contains("-> [[[f32 ; 2] ; 5] ; 5]"));
        assert!(sink.contains("out : & mut impl FnMut (usize , f32)"));
        // Every output index once, and every statement of the returning form.
        for k in 0..50 {
            assert_eq!(
                sink.matches(&format!("out ({k} ,")).count(),
                1,
                "output {k}"
            );
        }
        let statements = |s: &str| {
            let mut v: Vec<String> = s
                .split(';')
                .map(|t| t.trim().to_string())
                .filter(|t| t.starts_with("let t"))
                .collect();
            v.sort();
            v
        };
        assert_eq!(statements(&sink), statements(&ret));
    }

    #[test]
    fn examples_add_one_doctest_per_function_and_nothing_else() {
        let plain = expand(quote!(precision = f64, encode(euler), decode(euler))).to_string();
        let with = expand(quote!(
            precision = f64,
            encode(euler),
            decode(euler),
            examples = my::kernels
        ))
        .to_string();
        assert_eq!(with.matches("# Example").count(), 2);
        assert_eq!(with.matches("my::kernels::encode_euler(").count(), 2); // own + decode's
        assert_eq!(with.matches("my::kernels::decode_euler(").count(), 1);
        // Only the doc strings differ: the same items once every doc attribute is dropped.
        let strip = |s: &str| {
            let mut file: syn::File = syn::parse_str(s).expect("items");
            for item in &mut file.items {
                if let syn::Item::Fn(f) = item {
                    f.attrs.retain(|a| !a.path().is_ident("doc"));
                }
            }
            quote::ToTokens::to_token_stream(&file).to_string()
        };
        assert_eq!(strip(&with), strip(&plain));
    }

    #[test]
    fn only_requested_kernels_are_emitted() {
        let s = expand(quote!(precision = f64, wigner_d2(euler, quaternion))).to_string();
        assert!(s.contains("wigner_d2_euler") && s.contains("wigner_d2_quaternion"));
        assert!(!s.contains("sh2_") && !s.contains("wigner_d2_matrix"));
        assert!(!s.contains("f32"));
    }

    #[test]
    fn bare_kernels_and_all_are_every_form_of_the_table() {
        let bare = expand(quote!(precision = f32, wigner_d2)).to_string();
        let listed = expand(quote!(
            precision = f32,
            wigner_d2(euler, quaternion, matrix)
        ))
        .to_string();
        assert_eq!(bare, listed);
        let all = expand(quote!(precision = f64, all)).to_string();
        for e in s2l2_codegen::table::entries() {
            assert!(
                all.contains(&format!("fn {} (", e.fn_name())),
                "{}",
                e.fn_name()
            );
        }
        let err = options::parse(quote!(precision = f32, all, sh2)).expect_err("twice");
        assert!(
            err.to_string().contains("kernel `sh2` given twice"),
            "{err}"
        );
        let err = options::parse(quote!(precision = f32, sh3)).expect_err("unknown");
        assert!(err.to_string().contains("unknown kernel `sh3`"), "{err}");
    }

    #[test]
    fn for_each_kernel_lists_the_table() {
        let input: table::Input = syn::parse2(quote!(my_callback, f32)).unwrap();
        let out = table::expand(input).to_string();
        assert!(out.starts_with("my_callback ! { [f32]"), "{out}");
        let n = s2l2_codegen::table::entries().len();
        assert_eq!(out.matches("kernel =").count(), n);
        assert!(out.contains(
            "name = encode_quaternion , soa = encode_quaternion_soa , camel = EncodeQuaternion , \
             trig = none , frame_name = q , frame = [(q : [array 4])] , second = [(s : [array 4])] , \
             output_name = r , output = [array 12] , lens = [4 4 12]"
        ), "{out}");
        assert!(out.contains("frame = [(theta : [scalar]) (phi : [scalar])]"));
        assert!(out.contains("second = [(u : [array 3])]"));
    }

    #[test]
    fn errors_name_the_problem() {
        for (input, msg) in [
            (quote!(sh2(quaternion)), "missing `precision"),
            (
                quote!(precision = f16, sh2(quaternion)),
                "unknown precision `f16`",
            ),
            (quote!(precision = f32), "no kernel requested"),
            (
                quote!(precision = f32, sh3(quaternion)),
                "unknown kernel `sh3`",
            ),
            (
                quote!(precision = f32, wigner_d2(theta_phi)),
                "has no form `theta_phi`",
            ),
            (quote!(precision = f32, sh2()), "list at least one form"),
            (
                quote!(precision = f32, sh2(euler, euler)),
                "form `euler` given twice",
            ),
            (
                quote!(precision = f32, sh2(euler), sh2(matrix)),
                "kernel `sh2` given twice",
            ),
            (
                quote!(precision = f32, precision = f64, sh2(euler)),
                "`precision` given twice",
            ),
            (quote!(colour = red, sh2(euler)), "unknown option `colour`"),
            (
                quote!(precision = f32, sh2(euler), inline = never),
                "unknown inline `never`",
            ),
            (
                quote!(precision = f32, sh2(euler), inline = always, inline = hint),
                "`inline` given twice",
            ),
            (
                quote!(precision = f32, sh2(euler), examples = a, examples = b),
                "`examples` given twice",
            ),
            (
                quote!(precision = f32, sh2(euler), output = array),
                "unknown output `array`",
            ),
            (
                quote!(precision = f32, sh2(euler), output = sink, output = sink),
                "`output` given twice",
            ),
            (
                quote!(precision = f32, sh2(euler), output = sink, examples = a),
                "take no `examples`",
            ),
            (
                quote!(precision = f32, decode(matrix), examples = a::b),
                "the example of `decode(matrix)` calls `encode_matrix`: add `encode(matrix)`",
            ),
            (
                quote!(precision = f32, encode(euler), decode(matrix), examples = a),
                "add `encode(matrix)`",
            ),
        ] {
            let err = options::parse(input).expect_err("an error");
            assert!(
                err.to_string().contains(msg),
                "{err} does not contain {msg}"
            );
        }
    }
}
