//! Inference with weights that no longer change. Before each convolution the fast paths derive
//! operands from its weights: the batch norm folded in, the weight permuted into the GEMM's
//! (tap, channel) layout with the bias as a column: passes over every weight, every forward.
//! A frozen net ([`super::Net::freeze`]) keeps what it derived, per layer, from one forward to
//! the next. It pays where weights are large against the pixels they meet: the direct-
//! regression net (58 M weights) 57 -> 45 ms at one thread, 36 -> 27 at two; GR-ConvNet a few
//! per cent at two threads; no measurable change on HGG-CNN and the small nets
//! (`cargo bench --bench nets` against `-- --thawed`).
//!
//! The cache belongs to one net and is consulted only inside [`Frozen::run`], and only for a
//! layer named by [`layer`]; everywhere else (training, the stock path, wgpu) [`derive`] just
//! computes. A net that is trained further must not be frozen: its layers would keep the
//! derivations of the old weights.

use std::any::Any;
use std::cell::{Cell, RefCell};
use std::collections::HashMap;
use std::sync::{Arc, Mutex};

use burn::module::ParamId;

type Derived = Box<dyn Any + Send + Sync>;

/// A derived operand's key: its layer, its kind, and the shape it was derived from (a layer's
/// weight reaches a kind of derivation in another shape when its path changes with the input's
/// size, e.g. as the space-to-depth or polyphase rearrangement of the weight).
type Key = (ParamId, &'static str, [usize; 4]);

/// What a frozen net's layers derived from their weights, by layer and by kind.
#[derive(Default)]
pub struct Frozen {
    derived: Mutex<HashMap<Key, Derived>>,
}

thread_local! {
    static ACTIVE: RefCell<Option<Arc<Frozen>>> = const { RefCell::new(None) };
    static LAYER: Cell<Option<ParamId>> = const { Cell::new(None) };
}

/// Restores a thread-local's previous value when the scope ends (also on unwinding).
struct Restore<F: FnMut()>(F);
impl<F: FnMut()> Drop for Restore<F> {
    fn drop(&mut self) {
        (self.0)()
    }
}

impl Frozen {
    /// Runs `f` on this thread with this cache.
    pub fn run<R>(self: &Arc<Self>, f: impl FnOnce() -> R) -> R {
        let previous = ACTIVE.with(|a| a.replace(Some(self.clone())));
        let _restore = Restore(move || ACTIVE.with(|a| *a.borrow_mut() = previous.clone()));
        f()
    }

    /// How many derived operands it holds.
    pub fn len(&self) -> usize {
        self.derived.lock().expect("frozen cache").len()
    }

    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }
}

/// Runs `f` as the layer whose weight is `id`: what [`derive`] makes inside is that layer's.
pub fn layer<R>(id: ParamId, f: impl FnOnce() -> R) -> R {
    let previous = LAYER.with(|l| l.replace(Some(id)));
    let _restore = Restore(move || LAYER.with(|l| l.set(previous)));
    f()
}

/// `make()`, an operand of kind `kind` derived from a weight of shape `from`: in a frozen net's
/// current layer it is made once and kept.
pub fn derive<T: Clone + Send + Sync + 'static>(kind: &'static str, from: [usize; 4], make: impl FnOnce() -> T) -> T {
    let Some(id) = LAYER.with(|l| l.get()) else { return make() };
    let Some(frozen) = ACTIVE.with(|a| a.borrow().clone()) else { return make() };
    let key = (id, kind, from);
    if let Some(v) = frozen.derived.lock().expect("frozen cache").get(&key) {
        return v.downcast_ref::<T>().expect("one type per kind of derived operand").clone();
    }
    let v = make();
    frozen.derived.lock().expect("frozen cache").insert(key, Box::new(v.clone()));
    v
}
