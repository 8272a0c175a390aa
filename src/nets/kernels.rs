//! Which kernels a net's forward pass runs. The choice belongs to the net (`Net::kernels`, set
//! when it is built or loaded; `Fast` unless asked otherwise), and `Net::forward` runs under it;
//! the layers read it through `Kernels::active`, which is per thread and scoped to the call, so
//! nets with different kernels can run side by side (the equivalence tests do, in parallel).

use std::cell::Cell;

#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Kernels {
    /// Per layer the cheapest formulation (`ops::choose_path`); on the CPU's Flex device the
    /// host-memory kernels of `host.rs` (inference) and, with autodiff, the custom autodiff ops
    /// of `trainable.rs` (training).
    #[default]
    Fast,
    /// The same formulations as Burn ops on every device, differentiated by Burn's autodiff:
    /// what wgpu runs (and CPU training ran before `trainable.rs`).
    FastBurnOps,
    /// Burn's own `conv2d` / `conv_transpose2d`: the reference the others are tested against.
    Stock,
}

thread_local! {
    static ACTIVE: Cell<Kernels> = const { Cell::new(Kernels::Fast) };
}

impl Kernels {
    /// Run `f` on this thread with these kernels; the previous choice comes back afterwards.
    pub fn run<R>(self, f: impl FnOnce() -> R) -> R {
        struct Restore(Kernels);
        impl Drop for Restore {
            fn drop(&mut self) {
                ACTIVE.with(|a| a.set(self.0));
            }
        }
        let _restore = Restore(ACTIVE.with(|a| a.replace(self)));
        f()
    }

    /// The kernels of the forward pass running on this thread (`Fast` outside any).
    pub fn active() -> Kernels {
        ACTIVE.with(|a| a.get())
    }
}
