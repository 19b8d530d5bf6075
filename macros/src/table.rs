//! `for_each_kernel!`: the generator's kernel table ([`s2l2_codegen::table`]) as
//! tokens for a `macro_rules!` callback.

use proc_macro2::{Literal, TokenStream};
use quote::{format_ident, quote};
use s2l2_codegen::table::{entries, Entry, Shape};
use syn::parse::{Parse, ParseStream};
use syn::{Path, Token};

/// `CALLBACK` or `CALLBACK, TOKENS…`.
pub struct Input {
    callback: Path,
    prefix: TokenStream,
}

impl Parse for Input {
    fn parse(input: ParseStream<'_>) -> syn::Result<Input> {
        let callback = input.parse()?;
        let prefix = if input.is_empty() {
            TokenStream::new()
        } else {
            input.parse::<Token![,]>()?;
            input.parse()?
        };
        Ok(Input { callback, prefix })
    }
}

/// A shape as one token tree: `[scalar]`, `[array N]`, `[columns]`, `[complex5]`, `[complex5x5]`.
fn shape(s: Shape) -> TokenStream {
    match s {
        Shape::Scalar => quote!([scalar]),
        Shape::Array(n) => {
            let n = Literal::usize_unsuffixed(n);
            quote!([array #n])
        }
        Shape::Columns => quote!([columns]),
        Shape::Complex5 => quote!([complex5]),
        Shape::Complex5x5 => quote!([complex5x5]),
    }
}

fn entry(e: Entry) -> TokenStream {
    let kernel = format_ident!("{}", e.kernel.name());
    let form = format_ident!("{}", e.form.name());
    let name = format_ident!("{}", e.fn_name());
    let camel = format_ident!("{}", e.camel_name());
    let soa = format_ident!("{}_soa", e.fn_name());
    let frame_name = format_ident!("{}", e.frame_name());
    let output_name = format_ident!("{}", e.output_name());
    let trig = if e.has_angles() {
        quote!(angles)
    } else {
        quote!(none)
    };
    let param = |p: s2l2_codegen::table::Param| {
        let n = format_ident!("{}", p.name);
        let s = shape(p.shape);
        quote!((#n: #s))
    };
    let frame: Vec<_> = e.frame_params().into_iter().map(param).collect();
    let second: Vec<_> = e.second_param().into_iter().map(param).collect();
    let output = shape(e.output());
    let [na, nb, no] =
        [e.frame_len(), e.second_len(), e.output().len()].map(Literal::usize_unsuffixed);
    let summary = e.summary();
    quote! {
        {
            kernel = #kernel, form = #form, name = #name, soa = #soa, camel = #camel,
            trig = #trig, frame_name = #frame_name, frame = [#(#frame)*], second = [#(#second)*],
            output_name = #output_name, output = #output,
            lens = [#na #nb #no], summary = #summary,
        }
    }
}

/// The expansion: `CALLBACK! { [TOKENS…] {entry} … }`.
pub fn expand(input: Input) -> TokenStream {
    let Input { callback, prefix } = input;
    let items = entries().into_iter().map(entry);
    quote!(#callback! { [#prefix] #(#items)* })
}

/// The expansion of `for_each_arity!`: `CALLBACK! { [TOKENS…] {arity} … }`, one per
/// distinct `(frame_len, second_len, output_len)` of the table, in table order.
pub fn expand_arities(input: Input) -> TokenStream {
    let Input { callback, prefix } = input;
    let mut seen = Vec::new();
    for e in entries() {
        let lens = (e.frame_len(), e.second_len(), e.output().len());
        if !seen.contains(&lens) {
            seen.push(lens);
        }
    }
    let items = seen.into_iter().map(|(na, nb, no)| {
        let name = format_ident!("soa_{na}_{nb}_{no}");
        let ids = |p: &str, n: usize| (0..n).map(|i| format_ident!("{p}{i}")).collect::<Vec<_>>();
        let (a, b, o) = (ids("a", na), ids("b", nb), ids("o", no));
        let [na, nb, no] = [na, nb, no].map(Literal::usize_unsuffixed);
        quote! {
            { name = #name, lens = [#na #nb #no], a = [#(#a)*], b = [#(#b)*], o = [#(#o)*], }
        }
    });
    quote!(#callback! { [#prefix] #(#items)* })
}
