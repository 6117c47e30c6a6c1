//! Strict-priority (lexicographic) whole-body IK at the velocity level.
//!
//! Level `k` (0 = highest) is the problem
//!
//! ```text
//! v_k = argmin ‖W_k (A_k v − b_k)‖² + μ_k² ‖v − v_{k−1}‖²
//!       s.t.  A_i v = A_i v_i  for every higher level i < k,
//!             lb ≤ v ≤ ub      (joint position and velocity limits),
//! ```
//!
//! with `v_{−1} = 0`. The equality constraints keep every higher level at the optimum it reached
//! (Kanoun, Lamiraux and Wieber 2011), the least-squares objective acts as the slack that keeps
//! an unreachable level solvable, and the small damping `μ_k` makes each optimum unique and
//! well-conditioned near singularities. One tick integrates the last level's `v` over `dt`.
//!
//! Two solution paths give the same answer (tests check it):
//! - [`Method::NullSpace`] (default): each level is solved in the null space of the levels above
//!   (orthonormal basis peeled by column-pivoted Householder QR). When a level's solution lies
//!   within the bounds it is the exact constrained optimum (the bounds are inactive); when not,
//!   the level is re-solved by Clarabel as a QP over that null space with the bound rows that
//!   matter, adding violated rows for a few rounds, then all of them.
//! - [`Method::Clarabel`]: every level is one Clarabel QP over all variables with the higher
//!   levels as equality constraints and every bound row: the textbook formulation, slower.
//!
//! Module map: [`settings`](IkSettings) and errors ([`IkError`]); the tasks, each kind with its
//! row count, checks and rows (`task`); the [`WholeBodyIk`] core (`whole_body`: levels, tick,
//! bounds); its scratch (`workspace`); the null-space path (`null_space`) and its bounded
//! levels (`reduced_qp`); the reference path (`reference`); the QP solvers (`qp`); the dense
//! kernels (`dense`); the paper's stack ([`PaperStack`], `stack`).

mod dense;
mod error;
mod null_space;
mod qp;
mod reduced_qp;
mod reference;
mod settings;
mod stack;
mod task;
mod whole_body;
mod workspace;

pub use error::IkError;
pub use settings::{
    IkSettings, IkSettingsBuilder, Method, QpSettings, QpSettingsBuilder, StackSettings,
    StackSettingsBuilder,
};
pub use stack::{PaperStack, StackTasks};
pub use task::{ComAxes, Task, TaskKind};
pub use whole_body::{LevelId, LevelReport, TaskId, WholeBodyIk};
