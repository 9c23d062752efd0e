//! The truncated Sonine expansion itself (van Noije & Ernst 1998, MATH.md): the basis
//! `S_p(c^2)` ([`basis`], `eq:expansion`), the exact collision-moment tensor `M_p[k][l]`
//! ([`collision`], `eq:mu`, `eq:muapp`), the moment equations of the cooling (`eq:mu2`) and
//! heated (`eq:rec1`) states ([`equations`]), the physical quantities derived from a solution
//! ([`derived`]) and the paper's closed forms ([`closed_forms`], `eq:a2`, `eq:a2h`).

pub mod basis;
pub mod closed_forms;
pub mod collision;
pub mod derived;
pub mod equations;
