//! Streaming a long record through helper threads, so that it runs at the
//! speed of its slowest stage rather than the sum of all of them: the input
//! is read in chunks cut at newlines and parsed on worker threads, in order
//! ([`ParallelParse`]), or by one thread ahead of the consumer
//! ([`ReadAhead`]); worker threads format the output and one more writes it,
//! in order ([`ParallelWrite`]). napfld runs its model on the main thread
//! between the two.
//!
//! Items travel in batches over bounded channels, so memory stays bounded (a
//! few batches) whatever the record's length, and order is kept. Errors are
//! `io::Error`s, as the formats' writers give them: the first of the stream
//! in its order is the one reported, whichever thread met it first.
//!
//! A thread that cannot be started (no memory left for its stack, a
//! process limit) is an error, not a panic: [`ParallelWrite::spawn`]
//! returns it (after joining the threads it did start, so that the output
//! is dropped and its temporary file removed), and [`ReadAhead`] reads on
//! the caller's thread instead. [`ParallelWrite`]'s threads are joined on
//! every path, success or error, so the output they hold (an uncommitted
//! temporary file) is dropped and removed before the tool exits. A
//! [`ReadAhead`] dropped early is not joined: its thread may be blocked
//! reading a slow pipe (`sleep 60 | napfld --input -`), and waiting for it
//! would hold the error back; it holds nothing but its input, and ends at
//! its next batch or with the process.

use std::collections::BTreeMap;
use std::io::{self, Read, Write};
use std::sync::mpsc::{sync_channel, Receiver, SyncSender};
use std::sync::{Arc, Mutex};
use std::thread::{Builder, JoinHandle};

/// Items per batch: large enough to make the channel cost negligible, small
/// enough to keep the working set in cache.
pub const BATCH: usize = 2048;
/// Batches in flight per channel.
const DEPTH: usize = 4;
/// Bytes a formatted item is expected to take (a trace row is about 320).
const ITEM_BYTES: usize = 320;
/// Stack of each helper thread. They parse or format one batch at a time
/// and recurse nowhere; a modest stack keeps the process's address space
/// small (a memory limit such as `ulimit -v` counts every reserved stack).
const STACK: usize = 1024 * 1024;

/// A helper thread named `name`, with the pipeline's stack.
fn thread(name: &str) -> Builder {
    Builder::new().name(name.to_string()).stack_size(STACK)
}

/// An iterator fed by a thread that runs `make()`'s iterator ahead of the
/// consumer. An error ends the stream after it is delivered. Dropped early,
/// it lets the thread run on only until its next batch cannot be sent.
pub struct ReadAhead<T, E> {
    rx: Option<Receiver<Vec<Result<T, E>>>>,
    batch: std::vec::IntoIter<Result<T, E>>,
    handle: Option<JoinHandle<()>>,
    /// The input read on the caller's thread, when no reader thread could
    /// be started.
    inline: Option<Box<dyn Iterator<Item = Result<T, E>>>>,
}

/// `make`, kept where the caller can take it back if the thread meant to run
/// it cannot be started (`Builder::spawn` drops its closure on failure).
type Job<F> = Arc<Mutex<Option<F>>>;

fn take<F>(job: &Job<F>) -> Option<F> {
    match job.lock() {
        Ok(mut f) => f.take(),
        Err(poisoned) => poisoned.into_inner().take(),
    }
}

impl<T: Send + 'static, E: Send + 'static> ReadAhead<T, E> {
    /// Starts the reader thread. `make` builds the iterator inside the thread
    /// (so that nothing it holds needs to be `Send`). If the thread cannot be
    /// started, the iterator is built and read on the caller's thread.
    pub fn spawn<I, F>(make: F) -> ReadAhead<T, E>
    where
        F: FnOnce() -> Result<I, E> + Send + 'static,
        I: Iterator<Item = Result<T, E>> + 'static,
    {
        let (tx, rx) = sync_channel::<Vec<Result<T, E>>>(DEPTH);
        let job: Job<F> = Arc::new(Mutex::new(Some(make)));
        let theirs = job.clone();
        let spawned = thread("nap-read-ahead").spawn(move || {
            let Some(make) = take(&theirs) else { return };
            let it = match make() {
                Ok(it) => it,
                Err(e) => {
                    // If the receiver has gone, nobody wants the error.
                    let _unused = tx.send(vec![Err(e)]);
                    return;
                }
            };
            let mut batch = Vec::with_capacity(BATCH);
            for item in it {
                let stop = item.is_err();
                batch.push(item);
                if stop || batch.len() == BATCH {
                    let full = std::mem::replace(&mut batch, Vec::with_capacity(BATCH));
                    if tx.send(full).is_err() || stop {
                        return;
                    }
                }
            }
            if !batch.is_empty() {
                let _unused = tx.send(batch);
            }
        });
        match spawned {
            Ok(handle) => ReadAhead {
                rx: Some(rx),
                batch: Vec::new().into_iter(),
                handle: Some(handle),
                inline: None,
            },
            Err(_) => {
                let inline: Box<dyn Iterator<Item = Result<T, E>>> = match take(&job).map(|m| m()) {
                    Some(Ok(it)) => Box::new(it),
                    Some(Err(e)) => Box::new(std::iter::once(Err(e))),
                    None => Box::new(std::iter::empty()),
                };
                ReadAhead {
                    rx: None,
                    batch: Vec::new().into_iter(),
                    handle: None,
                    inline: Some(inline),
                }
            }
        }
    }
}

impl<T, E> Iterator for ReadAhead<T, E> {
    type Item = Result<T, E>;
    fn next(&mut self) -> Option<Result<T, E>> {
        if let Some(it) = self.inline.as_mut() {
            let item = it.next();
            if matches!(item, None | Some(Err(_))) {
                // As from the thread: an error ends the stream (with no
                // receiver either, `next` gives `None` from now on).
                self.inline = None;
            }
            return item;
        }
        loop {
            if let Some(item) = self.batch.next() {
                return Some(item);
            }
            let rx = self.rx.as_ref()?;
            match rx.recv() {
                Ok(b) => self.batch = b.into_iter(),
                Err(_) => {
                    // The thread is done. It cannot panic on input (the
                    // readers return errors); if it did, re-raise it here.
                    if let Some(h) = self.handle.take() {
                        if let Err(p) = h.join() {
                            std::panic::resume_unwind(p);
                        }
                    }
                    return None;
                }
            }
        }
    }
}

/// The error of a thread that cannot be started, saying so.
fn cannot_start(e: io::Error) -> io::Error {
    io::Error::new(e.kind(), format!("cannot start a thread: {e}"))
}

/// Buffers handed back by the stage that is done with them to the stage
/// that fills them, so that a long record reuses a few buffers instead of
/// allocating (and the allocator mapping, zeroing and unmapping) one per
/// batch: at these sizes (hundreds of kB) that cost the kernel a tenth of
/// napfld's time. At most [`POOL`] are kept; more are freed.
pub struct Pool<T>(Arc<Mutex<Vec<T>>>);

/// Buffers a [`Pool`] keeps: the batches in flight, and a few more.
const POOL: usize = 4 * DEPTH;

impl<T> Clone for Pool<T> {
    fn clone(&self) -> Self {
        Pool(self.0.clone())
    }
}

impl<T> Default for Pool<T> {
    fn default() -> Self {
        Pool(Arc::new(Mutex::new(Vec::new())))
    }
}

impl<T> Pool<T> {
    /// A buffer handed back, if any.
    pub fn take(&self) -> Option<T> {
        // A poisoned lock (a panicking thread) only costs the reuse.
        self.0.lock().ok()?.pop()
    }

    /// Hands `item` back for reuse (or frees it, if the pool is full).
    pub fn put(&self, item: T) {
        if let Ok(mut v) = self.0.lock() {
            if v.len() < POOL {
                v.push(item);
            }
        }
    }
}

impl<T> Pool<Vec<T>> {
    /// An empty vector of at least `capacity`: one handed back, or new.
    pub fn vec(&self, capacity: usize) -> Vec<T> {
        match self.take() {
            Some(mut v) => {
                v.clear();
                v.reserve(capacity);
                v
            }
            None => Vec::with_capacity(capacity),
        }
    }
}

/// Bytes of input per chunk handed to a parser: large enough that a chunk
/// holds a thousand rows (the channel and thread costs vanish), small enough
/// that the chunks in flight stay in cache.
pub const CHUNK: usize = 1 << 18;

/// How the last line of a [`Chunk`] ends.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ChunkEnd {
    /// With a newline, as every line before it does.
    Newline,
    /// At the end of the input, without a newline (or the chunk is empty).
    Eof,
    /// Not at all: the line outgrew the chunk and is longer than the
    /// `max_line` bytes asked for; the chunk holds its first `max_line + 1`
    /// bytes. Nothing follows.
    Overlong,
}

/// A piece of the input: whole lines, the first of them starting where the
/// previous chunk's last line ended.
pub struct Chunk {
    /// The bytes, straight from the reads.
    pub bytes: Vec<u8>,
    /// How its last line ends.
    pub end: ChunkEnd,
    /// Where to hand `bytes` back when done with them (see [`Pool`]).
    pub recycle: Pool<Vec<u8>>,
}

impl std::fmt::Debug for Chunk {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Chunk")
            .field("bytes", &self.bytes.len())
            .field("end", &self.end)
            .finish()
    }
}

/// A chunk's parse in the making: the parser's answer arrives here.
type Slot<P> = io::Result<Receiver<P>>;

/// An input read in chunks cut after a newline, each parsed on one of a few
/// worker threads, the results delivered in the input's order: so that
/// parsing, the costly part of reading a text record, runs on as many cores
/// as are free.
///
/// One thread reads the input straight into chunk buffers of about
/// [`CHUNK`] bytes and hands each, with a one-shot reply channel, to the
/// workers; the reply channels go to the consumer in order, so no result
/// waits in a reordering buffer. Bounded channels keep a few chunks in
/// flight. A read error ends the stream after the chunks before it.
/// Dropped early, its threads stop when they next find the consumer gone.
pub struct ParallelParse<P> {
    order: Receiver<Slot<P>>,
    threads: Vec<JoinHandle<()>>,
}

impl<P: Send + 'static> ParallelParse<P> {
    /// Starts reading `r` (already past any header) with `workers` parsers,
    /// each with its own state from `make`, parsing a chunk with `parse`.
    /// A line is passed whole when it fits the chunk being read (the parser
    /// checks line lengths); one that outgrows it and is longer than
    /// `max_line` bytes ends the input with an [`ChunkEnd::Overlong`] chunk
    /// of its first `max_line + 1` bytes, so that a chunk never holds more
    /// than about `2 * max(CHUNK, max_line)` bytes whatever the input. A
    /// thread that cannot be started is an error; the threads started before
    /// it end (their channels close) and are joined.
    pub fn spawn<R, S, M, F>(
        r: R,
        max_line: usize,
        workers: usize,
        make: M,
        parse: F,
    ) -> io::Result<ParallelParse<P>>
    where
        R: Read + Send + 'static,
        S: 'static,
        M: Fn() -> S + Send + Sync + 'static,
        F: Fn(&mut S, Chunk) -> P + Send + Sync + 'static,
    {
        let workers = workers.max(1);
        let (order_tx, order) = sync_channel::<Slot<P>>(DEPTH * workers);
        let (work_tx, work_rx) = sync_channel::<(Chunk, SyncSender<P>)>(workers);
        let work_rx = Arc::new(Mutex::new(work_rx));
        let (make, parse) = (Arc::new(make), Arc::new(parse));
        let mut started = ParallelParse {
            order,
            threads: Vec::new(),
        };
        for _ in 0..workers {
            let (work_rx, make, parse) = (work_rx.clone(), make.clone(), parse.clone());
            let worker = thread("nap-parse").spawn(move || {
                let mut state = make();
                loop {
                    // The lock is held only to take the next chunk; a
                    // poisoned lock means another worker panicked.
                    let next = match work_rx.lock() {
                        Ok(rx) => rx.recv(),
                        Err(_) => return,
                    };
                    let Ok((chunk, reply)) = next else { return };
                    // The consumer may have gone: nobody wants it then.
                    let _unused = reply.send(parse(&mut state, chunk));
                }
            });
            match worker {
                Ok(h) => started.threads.push(h),
                Err(e) => {
                    // Closing the work channel ends the workers started.
                    drop(work_tx);
                    started.join();
                    return Err(cannot_start(e));
                }
            }
        }
        let reader = thread("nap-read").spawn(move || {
            read_chunks(r, max_line, |chunk| {
                let (reply, answer) = sync_channel(1);
                order_tx.send(Ok(answer)).is_ok() && work_tx.send((chunk, reply)).is_ok()
            })
            .unwrap_or_else(|e| {
                // Delivered after the chunks before it; if the consumer has
                // gone, nobody wants it.
                let _unused = order_tx.send(Err(e));
            });
        });
        match reader {
            Ok(h) => started.threads.push(h),
            Err(e) => {
                // The closure, and with it the work channel, is dropped:
                // the workers end.
                started.join();
                return Err(cannot_start(e));
            }
        }
        Ok(started)
    }
}

/// Reads `r` into chunks cut after their last newline and gives each to
/// `send` until it returns false or the input ends.
fn read_chunks<R: Read>(
    mut r: R,
    max_line: usize,
    mut send: impl FnMut(Chunk) -> bool,
) -> io::Result<()> {
    let mut carry: Vec<u8> = Vec::new();
    let pool = Pool::default();
    loop {
        let mut bytes = pool.vec(CHUNK.max(carry.len() * 2));
        bytes.append(&mut carry);
        let end = loop {
            if bytes.len() == bytes.capacity() {
                bytes.reserve(bytes.len());
            }
            let want = bytes.capacity() - bytes.len();
            let before = bytes.len();
            let got = (&mut r).take(want as u64).read_to_end(&mut bytes)?;
            if let Some(i) = bytes[before..].iter().rposition(|&b| b == b'\n') {
                carry.extend_from_slice(&bytes[before + i + 1..]);
                bytes.truncate(before + i + 1);
                break ChunkEnd::Newline;
            }
            if got == 0 {
                break ChunkEnd::Eof;
            }
            // No newline yet: the chunk is one unfinished line so far (the
            // carry never holds a newline).
            if bytes.len() > max_line {
                bytes.truncate(max_line + 1);
                break ChunkEnd::Overlong;
            }
        };
        let recycle = pool.clone();
        if (end == ChunkEnd::Eof && bytes.is_empty())
            || !send(Chunk {
                bytes,
                end,
                recycle,
            })
        {
            return Ok(());
        }
        if end != ChunkEnd::Newline {
            return Ok(());
        }
    }
}

impl<P> Iterator for ParallelParse<P> {
    type Item = io::Result<P>;
    fn next(&mut self) -> Option<io::Result<P>> {
        match self.order.recv() {
            Ok(Ok(answer)) => match answer.recv() {
                Ok(p) => Some(Ok(p)),
                // Its worker died before answering: it panicked.
                Err(_) => {
                    self.join();
                    Some(Err(io::Error::other("a parser thread stopped")))
                }
            },
            Ok(Err(e)) => Some(Err(e)),
            Err(_) => {
                self.join();
                None
            }
        }
    }
}

impl<P> ParallelParse<P> {
    /// Waits for the threads once the stream has ended; re-raises a panic
    /// (they cannot panic on input: the parsers return errors).
    fn join(&mut self) {
        for h in self.threads.drain(..) {
            if let Err(p) = h.join() {
                std::panic::resume_unwind(p);
            }
        }
    }
}

/// A batch's place in the stream and its items (or bytes).
type Numbered<X> = (u64, X);

/// Formatting spread over worker threads, writing in order: items are
/// batched, each batch is formatted into bytes by one of `workers` threads,
/// and one more thread writes the byte buffers to the output in their
/// original order. Formatting a trace's numbers costs more than computing
/// them; this is what lets napfld stream faster than one core formats.
///
/// A formatter's error stops the output: nothing after the failing batch is
/// written, and [`ParallelWrite::finish`] (or a later
/// [`ParallelWrite::write`]) returns the error of the earliest failing
/// batch. Dropped before `finish`, it stops and joins its threads, so that
/// the output they hold (an uncommitted file) is dropped, and removed.
pub struct ParallelWrite<T: Send + 'static, W: Send + 'static> {
    tx: Option<SyncSender<Numbered<Vec<T>>>>,
    batch: Vec<T>,
    /// Batches the workers are done with, and byte buffers the writer is.
    batches: Pool<Vec<T>>,
    seq: u64,
    workers: Vec<JoinHandle<Result<(), Numbered<io::Error>>>>,
    writer: Option<JoinHandle<io::Result<W>>>,
}

impl<T: Send + 'static, W: Write + Send + 'static> ParallelWrite<T, W> {
    /// Starts `workers` formatters, each with its own state from `make`
    /// and formatting a batch with `format`, and the writer over `out`. A
    /// thread that cannot be started is an error; the threads started
    /// before it are joined and `out` is dropped.
    pub fn spawn<S, M, F>(
        out: W,
        workers: usize,
        make: M,
        format: F,
    ) -> io::Result<ParallelWrite<T, W>>
    where
        S: 'static,
        M: Fn() -> S + Send + Sync + 'static,
        F: Fn(&mut S, &[T], &mut Vec<u8>) -> io::Result<()> + Send + Sync + 'static,
    {
        let (tx, rx) = sync_channel::<Numbered<Vec<T>>>(DEPTH);
        let (btx, brx) = sync_channel::<Numbered<Vec<u8>>>(DEPTH * workers.max(1));
        let rx = Arc::new(Mutex::new(rx));
        let make = Arc::new(make);
        let format = Arc::new(format);
        let batches = Pool::default();
        let buffers: Pool<Vec<u8>> = Pool::default();
        let mut started = ParallelWrite {
            tx: Some(tx),
            batch: Vec::new(),
            batches: batches.clone(),
            seq: 0,
            workers: Vec::new(),
            writer: None,
        };
        for _ in 0..workers.max(1) {
            let (rx, btx) = (rx.clone(), btx.clone());
            let (make, format) = (make.clone(), format.clone());
            let (batches, buffers) = (batches.clone(), buffers.clone());
            let worker = thread("nap-format").spawn(move || -> Result<(), Numbered<io::Error>> {
                let mut state = make();
                loop {
                    // The lock is held only to take the next batch; a
                    // poisoned lock means another worker panicked.
                    let next = match rx.lock() {
                        Ok(rx) => rx.recv(),
                        Err(_) => return Ok(()),
                    };
                    let Ok((seq, batch)) = next else {
                        return Ok(());
                    };
                    let mut bytes = buffers.vec(batch.len() * ITEM_BYTES);
                    format(&mut state, &batch, &mut bytes).map_err(|e| (seq, e))?;
                    let mut batch = batch;
                    // What a batch holds is dropped here, its room kept.
                    batch.clear();
                    batches.put(batch);
                    if btx.send((seq, bytes)).is_err() {
                        return Ok(());
                    }
                }
            });
            // On an error `started` is dropped: its channel closes, and the
            // workers it holds are joined.
            started.workers.push(worker.map_err(cannot_start)?);
        }
        drop(btx);
        let writer = thread("nap-write").spawn(move || -> io::Result<W> {
            let mut out = out;
            let mut pending = BTreeMap::new();
            let mut next = 0u64;
            for (seq, bytes) in brx {
                pending.insert(seq, bytes);
                while let Some(b) = pending.remove(&next) {
                    out.write_all(&b)?;
                    buffers.put(b);
                    next += 1;
                }
            }
            Ok(out)
        });
        // Without a writer thread, `out` went with its closure, dropped.
        started.writer = Some(writer.map_err(cannot_start)?);
        started.batch = Vec::with_capacity(BATCH);
        Ok(started)
    }

    /// True when the next item starts a batch (a worker formats it without
    /// the items before it).
    pub fn at_batch_start(&self) -> bool {
        self.batch.is_empty()
    }

    /// Queues one item.
    pub fn write(&mut self, item: T) -> io::Result<()> {
        self.batch.push(item);
        if self.batch.len() == BATCH {
            self.send_batch()?;
        }
        Ok(())
    }

    fn send_batch(&mut self) -> io::Result<()> {
        let full = std::mem::replace(&mut self.batch, self.batches.vec(BATCH));
        let seq = self.seq;
        self.seq += 1;
        let sent = self
            .tx
            .as_ref()
            .is_some_and(|tx| tx.send((seq, full)).is_ok());
        if sent {
            Ok(())
        } else {
            Err(self
                .join()
                .err()
                .unwrap_or_else(|| io::Error::other("the output threads stopped")))
        }
    }

    /// Stops the workers and the writer and returns the writer's result,
    /// or the error of the earliest batch a worker failed on.
    fn join(&mut self) -> io::Result<W> {
        self.tx = None;
        let mut first: Option<Numbered<io::Error>> = None;
        for h in self.workers.drain(..) {
            let failed = match h.join() {
                Ok(Ok(())) => continue,
                Ok(Err(e)) => e,
                Err(_) => (u64::MAX, io::Error::other("a formatter panicked")),
            };
            if first.as_ref().is_none_or(|f| failed.0 < f.0) {
                first = Some(failed);
            }
        }
        let written = match self.writer.take() {
            Some(h) => h
                .join()
                .map_err(|_| io::Error::other("the output thread panicked"))?,
            None => Err(io::Error::other("the output thread already finished")),
        };
        match first {
            Some((_, e)) => Err(e),
            None => written,
        }
    }

    /// Sends what is left, waits for every thread and returns the output.
    pub fn finish(mut self) -> io::Result<W> {
        if !self.batch.is_empty() {
            self.send_batch()?;
        }
        self.join()
    }
}

impl<T: Send + 'static, W: Send + 'static> Drop for ParallelWrite<T, W> {
    /// On an early return the threads are stopped and joined, so that the
    /// output they hold (an uncommitted file) is dropped and removed. They
    /// wait on nothing but these channels, so the join cannot hang.
    fn drop(&mut self) {
        self.tx = None;
        for h in self.workers.drain(..) {
            // A worker's error has no one to go to once the caller has gone.
            let _unused = h.join();
        }
        if let Some(h) = self.writer.take() {
            let _unused = h.join();
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::sync::atomic::{AtomicUsize, Ordering};
    use std::sync::mpsc::channel;
    use std::time::Duration;

    /// How long a test waits for a thread to stop before it calls that a
    /// hang: far beyond any scheduling delay.
    const PATIENCE: Duration = Duration::from_secs(30);

    /// Items formatted as decimal lines, `fail_at` an item that fails.
    fn lines(
        out: Vec<u8>,
        workers: usize,
        fail_at: impl Fn(u64) -> bool + Send + Sync + 'static,
    ) -> ParallelWrite<u64, Vec<u8>> {
        ParallelWrite::spawn(
            out,
            workers,
            || (),
            move |_, batch: &[u64], bytes| {
                for &i in batch {
                    if fail_at(i) {
                        return Err(io::Error::other(format!("item {i} fails")));
                    }
                    writeln!(bytes, "{i}")?;
                }
                Ok(())
            },
        )
        .expect("threads start")
    }

    #[test]
    fn order_is_kept_across_batches_and_workers() {
        let n = 10 * BATCH as u64 + 17;
        for workers in [1, 2, 5] {
            let mut w = lines(Vec::new(), workers, |_| false);
            for i in 0..n {
                w.write(i).unwrap();
            }
            let out = String::from_utf8(w.finish().unwrap()).unwrap();
            let want: String = (0..n).map(|i| format!("{i}\n")).collect();
            assert!(
                out == want,
                "{workers} workers: the lines came out of order"
            );
        }
        assert_eq!(lines(Vec::new(), 2, |_| false).finish().unwrap(), b"");
    }

    #[test]
    fn an_error_in_mid_stream_is_the_earliest_one() {
        // Every item from 3 batches on fails; whichever worker meets its
        // failure first, the error is the earliest item's.
        let first_bad = 3 * BATCH as u64 + 5;
        for _ in 0..20 {
            let mut w = lines(Vec::new(), 3, move |i| i >= first_bad);
            let mut sent = Ok(());
            for i in 0..20 * BATCH as u64 {
                sent = w.write(i);
                if sent.is_err() {
                    break;
                }
            }
            let e = match sent {
                Err(e) => e,
                Ok(()) => w.finish().unwrap_err(),
            };
            assert_eq!(e.to_string(), format!("item {first_bad} fails"));
        }
    }

    /// A writer that says when it is dropped.
    struct Watched(std::sync::mpsc::Sender<()>);

    impl Write for Watched {
        fn write(&mut self, buf: &[u8]) -> io::Result<usize> {
            Ok(buf.len())
        }
        fn flush(&mut self) -> io::Result<()> {
            Ok(())
        }
    }

    impl Drop for Watched {
        fn drop(&mut self) {
            // The test may have stopped listening.
            let _unused = self.0.send(());
        }
    }

    #[test]
    fn an_early_drop_stops_the_threads_and_drops_the_output() {
        let (tx, dropped) = channel();
        let mut w = ParallelWrite::spawn(
            Watched(tx),
            2,
            || (),
            |_, batch: &[u64], bytes: &mut Vec<u8>| {
                bytes.extend(batch.iter().map(|&i| i as u8));
                Ok(())
            },
        )
        .unwrap();
        for i in 0..3 * BATCH as u64 {
            w.write(i).unwrap();
        }
        drop(w);
        // Joined in the drop: the output is gone by now.
        assert_eq!(dropped.try_recv(), Ok(()));
    }

    /// An endless input that counts what it yields and says when it is
    /// dropped (when the reader thread ends).
    struct Endless {
        yielded: Arc<AtomicUsize>,
        dropped: std::sync::mpsc::Sender<()>,
    }

    impl Iterator for Endless {
        type Item = Result<usize, String>;
        fn next(&mut self) -> Option<Self::Item> {
            Some(Ok(self.yielded.fetch_add(1, Ordering::SeqCst)))
        }
    }

    impl Drop for Endless {
        fn drop(&mut self) {
            let _unused = self.dropped.send(());
        }
    }

    #[test]
    fn read_ahead_keeps_order_and_stops_after_an_error() {
        let items: Vec<Result<usize, String>> = (0..3 * BATCH + 7)
            .map(|i| {
                if i == 2 * BATCH + 1 {
                    Err(format!("bad {i}"))
                } else {
                    Ok(i)
                }
            })
            .collect();
        let got: Vec<Result<usize, String>> =
            ReadAhead::spawn(move || Ok(items.into_iter())).collect();
        assert_eq!(got.len(), 2 * BATCH + 2, "the error ends the stream");
        assert!(got[..2 * BATCH + 1]
            .iter()
            .enumerate()
            .all(|(i, r)| r == &Ok(i)));
        assert_eq!(got.last(), Some(&Err(format!("bad {}", 2 * BATCH + 1))));
        let failed: Vec<Result<usize, String>> = ReadAhead::spawn(|| {
            Err::<std::vec::IntoIter<Result<usize, String>>, _>("no file".to_string())
        })
        .collect();
        assert_eq!(failed, vec![Err("no file".to_string())]);
    }

    #[test]
    fn read_ahead_dropped_early_stops_its_reader() {
        let yielded = Arc::new(AtomicUsize::new(0));
        let (tx, stopped) = channel();
        let counter = yielded.clone();
        let mut r = ReadAhead::spawn(move || {
            Ok(Endless {
                yielded: counter,
                dropped: tx,
            })
        });
        assert_eq!(r.next(), Some(Ok(0)));
        drop(r);
        // The reader ends when its next batch finds no receiver.
        assert_eq!(stopped.recv_timeout(PATIENCE), Ok(()));
        // It read at most the batches in flight, not an endless input.
        assert!(yielded.load(Ordering::SeqCst) <= (DEPTH + 2) * BATCH);
    }

    /// An input read a few bytes at a time (as a pipe gives it), that
    /// fails after `fail_after` bytes if asked, counts the bytes it gave
    /// and says when it is dropped.
    struct Trickle {
        data: Vec<u8>,
        at: usize,
        piece: usize,
        fail_after: Option<usize>,
        given: Arc<AtomicUsize>,
        dropped: Option<std::sync::mpsc::Sender<()>>,
    }

    impl Trickle {
        fn new(data: Vec<u8>, piece: usize) -> Trickle {
            Trickle {
                data,
                at: 0,
                piece,
                fail_after: None,
                given: Arc::new(AtomicUsize::new(0)),
                dropped: None,
            }
        }
    }

    impl Read for Trickle {
        fn read(&mut self, buf: &mut [u8]) -> io::Result<usize> {
            if self.fail_after.is_some_and(|n| self.at >= n) {
                return Err(io::Error::other("the disk failed"));
            }
            let n = self.piece.min(buf.len());
            // Endless (repeating) when the data is used up and there is no
            // failure planned: for the early-drop test.
            let mut k = 0;
            while k < n {
                if self.at >= self.data.len() {
                    if self.dropped.is_none() {
                        break;
                    }
                    self.at = 0;
                }
                buf[k] = self.data[self.at];
                self.at += 1;
                k += 1;
            }
            self.given.fetch_add(k, Ordering::SeqCst);
            Ok(k)
        }
    }

    impl Drop for Trickle {
        fn drop(&mut self) {
            if let Some(tx) = &self.dropped {
                let _unused = tx.send(());
            }
        }
    }

    /// Chunks of `r`, as they come (each parse returns its chunk).
    fn chunks_of(r: Trickle, max_line: usize, workers: usize) -> Vec<io::Result<Chunk>> {
        ParallelParse::spawn(r, max_line, workers, || (), |_, c| c)
            .expect("threads start")
            .collect()
    }

    /// Lines of varied lengths, some long, the last without a newline.
    fn text(lines: usize) -> Vec<u8> {
        let mut t = Vec::new();
        for i in 0..lines {
            let len = (i * 7919) % 300 + if i % 97 == 0 { 5000 } else { 0 };
            t.extend(std::iter::repeat_n(b'a' + (i % 26) as u8, len));
            if i + 1 < lines {
                t.push(b'\n');
            }
        }
        t
    }

    #[test]
    fn chunks_are_whole_lines_in_order_and_lose_nothing() {
        let data = text(20_000);
        assert!(data.len() > 10 * CHUNK);
        for (piece, workers) in [(1 << 20, 1), (7, 2), (4096, 5)] {
            let got = chunks_of(Trickle::new(data.clone(), piece), 1 << 20, workers);
            let mut joined = Vec::new();
            for (i, c) in got.iter().enumerate() {
                let c = c.as_ref().expect("no read error");
                let last = i + 1 == got.len();
                // Every chunk but the last ends a line; the last ends the
                // input, which has no final newline.
                assert_eq!(
                    c.end,
                    if last {
                        ChunkEnd::Eof
                    } else {
                        ChunkEnd::Newline
                    }
                );
                assert!(last || c.bytes.last() == Some(&b'\n'));
                assert!(!c.bytes.is_empty());
                joined.extend_from_slice(&c.bytes);
            }
            assert!(joined == data, "pieces of {piece}, {workers} workers");
        }
        // An empty input has no chunk; one ended by a newline has no empty
        // last chunk.
        assert!(chunks_of(Trickle::new(Vec::new(), 10), 100, 2).is_empty());
        let got = chunks_of(Trickle::new(b"a\nb\n".to_vec(), 1), 100, 2);
        assert_eq!(got.len(), 1);
        assert_eq!(got[0].as_ref().unwrap().bytes, b"a\nb\n");
    }

    #[test]
    fn a_line_over_the_limit_ends_the_input() {
        // A line that outgrows every chunk: cut at the limit.
        let max = 1000;
        let mut data = b"short\nlines\n".to_vec();
        data.extend(std::iter::repeat_n(b'x', 3 * CHUNK));
        data.extend_from_slice(b"\nnever read\n");
        let got = chunks_of(Trickle::new(data, 64), max, 2);
        let last = got.last().unwrap().as_ref().unwrap();
        assert_eq!(last.end, ChunkEnd::Overlong);
        assert_eq!(last.bytes.len(), max + 1);
        assert!(last.bytes.iter().all(|&b| b == b'x'));
        let before: Vec<u8> = got[..got.len() - 1]
            .iter()
            .flat_map(|c| c.as_ref().unwrap().bytes.clone())
            .collect();
        assert_eq!(before, b"short\nlines\n");
        // A long line within a chunk is passed whole (the parser refuses
        // it): nothing is lost or cut.
        let mut data = b"short\n".to_vec();
        data.extend(std::iter::repeat_n(b'x', max + 50));
        data.extend_from_slice(b"\nafter\n");
        let got = chunks_of(Trickle::new(data.clone(), 64), max, 2);
        let joined: Vec<u8> = got
            .iter()
            .flat_map(|c| c.as_ref().unwrap().bytes.clone())
            .collect();
        assert_eq!(joined, data);
        // Exactly the limit is a line like any other.
        let mut data = vec![b'y'; max];
        data.extend_from_slice(b"\nz");
        let got = chunks_of(Trickle::new(data.clone(), 64), max, 1);
        let joined: Vec<u8> = got
            .iter()
            .flat_map(|c| c.as_ref().unwrap().bytes.clone())
            .collect();
        assert_eq!(joined, data);
    }

    #[test]
    fn a_read_error_comes_after_the_chunks_before_it() {
        let data = text(20_000);
        let mut r = Trickle::new(data.clone(), 1000);
        r.fail_after = Some(3 * CHUNK + 10);
        let got = chunks_of(r, 1 << 20, 3);
        let (last, chunks) = got.split_last().unwrap();
        assert_eq!(last.as_ref().unwrap_err().to_string(), "the disk failed");
        let joined: Vec<u8> = chunks
            .iter()
            .flat_map(|c| c.as_ref().unwrap().bytes.clone())
            .collect();
        assert!(!chunks.is_empty() && data.starts_with(&joined));
    }

    #[test]
    fn a_parse_dropped_early_stops_its_reader() {
        let (tx, stopped) = channel();
        let mut r = Trickle::new(b"endless line\n".to_vec(), 4096);
        r.dropped = Some(tx);
        let given = r.given.clone();
        let mut p = ParallelParse::spawn(r, 1 << 20, 2, || (), |_, c: Chunk| c.bytes.len())
            .expect("threads start");
        assert!(p.next().is_some_and(|c| c.is_ok()));
        drop(p);
        // The reader ends when its next chunk finds no one waiting.
        assert_eq!(stopped.recv_timeout(PATIENCE), Ok(()));
        // It read the chunks in flight, not an endless input.
        assert!(given.load(Ordering::SeqCst) <= (3 * DEPTH + 4) * CHUNK);
    }
}
