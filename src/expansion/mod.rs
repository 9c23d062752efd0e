//! The truncated Sonine expansion itself (van Noije & Ernst 1998, theory.md#eq-expansion): the basis
//! `S_p(c^2)` ([`basis`], `theory.md#eq-expansion`), the exact collision-moment tensor `M_p[k][l]`
//! ([`collision`], `theory.md#eq-mu`, `theory.md#eq-muapp`), the moment equations of the cooling (`theory.md#eq-mu2`) and
//! heated (`theory.md#eq-rec1`) states ([`equations`]), the physical quantities derived from a solution
//! ([`derived`]) and the paper's closed forms ([`closed_forms`], `theory.md#eq-a2`, `theory.md#eq-a2h`).

pub mod basis;
pub mod closed_forms;
pub mod collision;
pub mod derived;
pub mod equations;
