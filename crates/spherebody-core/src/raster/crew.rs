//! The threads that draw a picture's bands beside the calling thread. Job 0 runs on the caller
//! and job k on helper k − 1, the same helper every frame, so that a band's buffers stay in
//! the cache of the core that uses them. Between jobs a helper spins for a while (`SPIN`)
//! before it parks: a frame takes a fraction of a millisecond, and waking a parked thread
//! costs 20–80 µs on a virtual machine, where the spinning hand-over costs under 1 µs.
//! (rayon's workers park after a few rounds without work, so a frame drawn with rayon paid
//! that wake-up every time; rayon still draws batches of frames, one frame per task.)

use std::any::Any;
use std::cell::UnsafeCell;
use std::sync::atomic::{AtomicU32, Ordering};
use std::sync::{Arc, Mutex, OnceLock};
use std::thread::JoinHandle;
use std::time::{Duration, Instant};

/// How long a helper waits for its next job spinning before it parks.
const SPIN: Duration = Duration::from_millis(2);

const IDLE: u32 = 0;
const POSTED: u32 = 1;
const DONE: u32 = 2;

/// A job as the helpers see it: a borrowed closure with its lifetime erased. `run` waits for
/// every helper it posted to before it returns (or unwinds), so the borrow outlives its use.
type Job = *const (dyn Fn(usize) + Sync + 'static);

struct Slot {
    state: AtomicU32,
    job: UnsafeCell<Option<(Job, usize)>>,
    panic: UnsafeCell<Option<Box<dyn Any + Send>>>,
}

// SAFETY: `job` and `panic` are written by one side and read by the other only across the
// Release/Acquire hand-over of `state` (the caller writes `job` while IDLE, the helper writes
// `panic` before DONE), and the job itself is `Sync`.
unsafe impl Sync for Slot {}
unsafe impl Send for Slot {}

struct Helper {
    slot: Arc<Slot>,
    thread: JoinHandle<()>,
}

/// The helpers, grown as needed and kept for the process's life.
#[derive(Default)]
pub(crate) struct Crew {
    helpers: Vec<Helper>,
    /// The process they belong to: a child made by fork() (Python's multiprocessing) has
    /// none of its parent's threads, so it starts a crew of its own.
    pid: u32,
}

/// The process's crew: one picture at a time uses it (another, on another thread at the same
/// moment, draws its bands on its own thread).
pub(crate) fn crew() -> &'static Mutex<Crew> {
    static CREW: OnceLock<Mutex<Crew>> = OnceLock::new();
    CREW.get_or_init(|| Mutex::new(Crew::default()))
}

fn helper_loop(slot: &Slot) {
    loop {
        let start = Instant::now();
        let mut turns = 0u32;
        while slot.state.load(Ordering::Acquire) != POSTED {
            turns = turns.wrapping_add(1);
            if turns.is_multiple_of(256) && start.elapsed() > SPIN {
                // Woken by the caller's unpark after POSTED (a token that an unpark before
                // this park leaves, so no wake-up is lost), or spuriously: checked again.
                std::thread::park();
            } else {
                std::hint::spin_loop();
            }
        }
        // SAFETY: the caller wrote the job before POSTED (Acquire above) and keeps it alive
        // until DONE.
        let (job, k) = unsafe { (*slot.job.get()).take() }.expect("a posted job");
        let result = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| unsafe { (*job)(k) }));
        if let Err(p) = result {
            // SAFETY: the caller reads it only after DONE.
            unsafe { *slot.panic.get() = Some(p) };
        }
        slot.state.store(DONE, Ordering::Release);
    }
}

impl Crew {
    /// Runs `job(0)` on the calling thread and `job(1)`, … `job(n − 1)` on helpers, and returns
    /// when all have finished (a helper's panic is resumed here). Jobs for helpers that could
    /// not be started (the system refused a thread) run on the calling thread after job 0.
    pub fn run(&mut self, n: usize, job: &(dyn Fn(usize) + Sync)) {
        if self.pid != std::process::id() {
            // The parent's helpers: their threads are not in this process (not detached or
            // joined, which would act on the parent's threads; their memory is left as is).
            std::mem::forget(std::mem::take(&mut self.helpers));
            self.pid = std::process::id();
        }
        while self.helpers.len() + 1 < n {
            let slot = Arc::new(Slot { state: AtomicU32::new(IDLE), job: UnsafeCell::new(None), panic: UnsafeCell::new(None) });
            let theirs = Arc::clone(&slot);
            let spawned = std::thread::Builder::new().name(format!("spherebody-band-{}", self.helpers.len() + 1)).spawn(move || helper_loop(&theirs));
            let Ok(thread) = spawned else { break };
            self.helpers.push(Helper { slot, thread });
        }
        // SAFETY (the lifetime erased): `Wait` below waits for every posted helper before this
        // function returns or unwinds.
        let erased: Job = unsafe { std::mem::transmute::<*const (dyn Fn(usize) + Sync + '_), Job>(job as *const _) };
        let posted = &self.helpers[..n.saturating_sub(1).min(self.helpers.len())];
        for (k, h) in posted.iter().enumerate() {
            // SAFETY: the helper is IDLE, so it does not read the job until POSTED.
            unsafe { *h.slot.job.get() = Some((erased, k + 1)) };
            h.slot.state.store(POSTED, Ordering::Release);
            h.thread.thread().unpark();
        }
        struct Wait<'a>(&'a [Helper]);
        impl Drop for Wait<'_> {
            fn drop(&mut self) {
                for h in self.0 {
                    let mut turns = 0u32;
                    while h.slot.state.load(Ordering::Acquire) != DONE {
                        // A helper the system has descheduled: let it have the core now and then.
                        turns = turns.wrapping_add(1);
                        if turns.is_multiple_of(4096) {
                            std::thread::yield_now();
                        } else {
                            std::hint::spin_loop();
                        }
                    }
                    h.slot.state.store(IDLE, Ordering::Relaxed);
                }
            }
        }
        let wait = Wait(posted);
        job(0);
        (posted.len() + 1..n).for_each(job);
        drop(wait);
        for h in posted {
            // SAFETY: the helper is IDLE again (after DONE, Acquire).
            if let Some(p) = unsafe { (*h.slot.panic.get()).take() } {
                std::panic::resume_unwind(p);
            }
        }
    }
}
