//! A thread started on the cores other than the caller's.

use std::thread;

/// Start `f` on a thread that runs on the cores other than the calling thread's (Linux, two or
/// more cores allowed; a plain thread elsewhere, or if the affinity calls are refused). A new
/// thread is queued on its parent's core and waits there until the parent blocks (0.65 ms,
/// measured with `perf sched` on the 2-core VM: the producer formatted alone until then); a
/// thread that sets its own affinity only does so once it runs, and left alone it ran beside the
/// producer on one core for the whole run. So the thread inherits the other cores' mask at its
/// creation: the caller takes that mask for the moment of the spawn, then its own core back.
pub(super) fn spawn_elsewhere<T: Send + 'static>(
    f: impl FnOnce() -> T + Send + 'static,
) -> thread::JoinHandle<T> {
    #[cfg(target_os = "linux")]
    {
        use rustix::thread::{sched_getaffinity, sched_getcpu, sched_setaffinity, CpuSet};
        if let Ok(own) = sched_getaffinity(None) {
            let here = sched_getcpu();
            let mut others = own;
            others.unset(here);
            if own.count() >= 2 && sched_setaffinity(None, &others).is_ok() {
                let handle = thread::spawn(f);
                // back to this core first (with the whole mask at once the caller would stay
                // beside the new thread), then the whole mask again
                let mut this_core = CpuSet::new();
                this_core.set(here);
                let _ = sched_setaffinity(None, &this_core);
                let _ = sched_setaffinity(None, &own);
                return handle;
            }
        }
    }
    thread::spawn(f)
}
