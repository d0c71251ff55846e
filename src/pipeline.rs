//! Helper threads so that a long record streams at the speed of its slowest
//! stage rather than the sum of all of them: one thread parses the input
//! ([`ReadAhead`]), the main thread runs the model, worker threads format
//! the output and one more writes it in order ([`ParallelWrite`]).
//!
//! Items travel in batches over bounded channels, so memory stays bounded
//! (a few batches) whatever the record's length, and order is kept.

use anyhow::{anyhow, Result};
use std::sync::mpsc::{sync_channel, Receiver, SyncSender};
use std::thread::JoinHandle;

/// Items per batch: large enough to make the channel cost negligible, small
/// enough to keep the working set in cache.
const BATCH: usize = 2048;
/// Batches in flight per channel.
const DEPTH: usize = 4;

/// An iterator fed by a thread that runs `make()`'s iterator ahead of the
/// consumer. An error ends the stream after it is delivered.
pub struct ReadAhead<T, E> {
    rx: Receiver<Vec<Result<T, E>>>,
    batch: std::vec::IntoIter<Result<T, E>>,
    handle: Option<JoinHandle<()>>,
}

impl<T: Send + 'static, E: Send + 'static> ReadAhead<T, E> {
    /// Starts the reader thread. `make` builds the iterator inside the thread
    /// (so that nothing it holds needs to be `Send`).
    pub fn spawn<I, F>(make: F) -> ReadAhead<T, E>
    where
        F: FnOnce() -> Result<I, E> + Send + 'static,
        I: Iterator<Item = Result<T, E>>,
    {
        let (tx, rx) = sync_channel::<Vec<Result<T, E>>>(DEPTH);
        let handle = std::thread::spawn(move || {
            let it = match make() {
                Ok(it) => it,
                Err(e) => {
                    // The receiver may have gone; nothing else to do then.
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
        ReadAhead {
            rx,
            batch: Vec::new().into_iter(),
            handle: Some(handle),
        }
    }
}

impl<T, E> Iterator for ReadAhead<T, E> {
    type Item = Result<T, E>;
    fn next(&mut self) -> Option<Result<T, E>> {
        loop {
            if let Some(item) = self.batch.next() {
                return Some(item);
            }
            match self.rx.recv() {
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

/// Formatting spread over worker threads, writing in order: items are
/// batched, each batch is formatted into bytes by one of `workers` threads,
/// and one more thread writes the byte buffers to the output in their
/// original order. Formatting a trace's numbers costs more than computing
/// them; this is what lets napfld stream faster than one core formats.
pub struct ParallelWrite<T: Send + 'static, W: Send + 'static> {
    tx: Option<SyncSender<(u64, Vec<T>)>>,
    batch: Vec<T>,
    seq: u64,
    workers: Vec<JoinHandle<Result<()>>>,
    writer: Option<JoinHandle<Result<W>>>,
}

impl<T: Send + 'static, W: std::io::Write + Send + 'static> ParallelWrite<T, W> {
    /// Starts `workers` formatters, each with its own state from `make`
    /// and formatting a batch with `format`, and the writer over `out`.
    pub fn spawn<S, M, F>(out: W, workers: usize, make: M, format: F) -> ParallelWrite<T, W>
    where
        S: 'static,
        M: Fn() -> S + Send + Sync + 'static,
        F: Fn(&mut S, &[T], &mut Vec<u8>) -> Result<()> + Send + Sync + 'static,
    {
        let (tx, rx) = sync_channel::<(u64, Vec<T>)>(DEPTH);
        let (btx, brx) = sync_channel::<(u64, Vec<u8>)>(DEPTH * workers.max(1));
        let rx = std::sync::Arc::new(std::sync::Mutex::new(rx));
        let make = std::sync::Arc::new(make);
        let format = std::sync::Arc::new(format);
        let workers = (0..workers.max(1))
            .map(|_| {
                let (rx, btx) = (rx.clone(), btx.clone());
                let (make, format) = (make.clone(), format.clone());
                std::thread::spawn(move || -> Result<()> {
                    let mut state = make();
                    loop {
                        // The lock is held only to take the next batch.
                        let next = rx
                            .lock()
                            .map_err(|_| anyhow!("a formatter panicked"))?
                            .recv();
                        let Ok((seq, batch)) = next else {
                            return Ok(());
                        };
                        let mut bytes = Vec::with_capacity(batch.len() * 320);
                        format(&mut state, &batch, &mut bytes)?;
                        if btx.send((seq, bytes)).is_err() {
                            return Ok(());
                        }
                    }
                })
            })
            .collect();
        drop(btx);
        let writer = std::thread::spawn(move || -> Result<W> {
            let mut out = out;
            let mut pending = std::collections::BTreeMap::new();
            let mut next = 0u64;
            for (seq, bytes) in brx {
                pending.insert(seq, bytes);
                while let Some(b) = pending.remove(&next) {
                    out.write_all(&b)?;
                    next += 1;
                }
            }
            Ok(out)
        });
        ParallelWrite {
            tx: Some(tx),
            batch: Vec::with_capacity(BATCH),
            seq: 0,
            workers,
            writer: Some(writer),
        }
    }

    /// Queues one item.
    pub fn write(&mut self, item: T) -> Result<()> {
        self.batch.push(item);
        if self.batch.len() == BATCH {
            self.send_batch()?;
        }
        Ok(())
    }

    fn send_batch(&mut self) -> Result<()> {
        let full = std::mem::replace(&mut self.batch, Vec::with_capacity(BATCH));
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
                .unwrap_or_else(|| anyhow!("the output threads stopped")))
        }
    }

    /// Stops the workers and the writer and returns the writer's result (a
    /// worker's error first).
    fn join(&mut self) -> Result<W> {
        self.tx = None;
        let mut first_err = None;
        for h in self.workers.drain(..) {
            match h.join() {
                Ok(Ok(())) => {}
                Ok(Err(e)) => {
                    first_err.get_or_insert(e);
                }
                Err(_) => {
                    first_err.get_or_insert(anyhow!("a formatter panicked"));
                }
            }
        }
        let written = match self.writer.take() {
            Some(h) => h
                .join()
                .map_err(|_| anyhow!("the output thread panicked"))?,
            None => Err(anyhow!("the output thread already finished")),
        };
        match first_err {
            Some(e) => Err(e),
            None => written,
        }
    }

    /// Sends what is left, waits for every thread and returns the output.
    pub fn finish(mut self) -> Result<W> {
        if !self.batch.is_empty() {
            self.send_batch()?;
        }
        self.join()
    }
}

impl<T: Send + 'static, W: Send + 'static> Drop for ParallelWrite<T, W> {
    /// On an early return the threads are stopped and joined, so that the
    /// output they hold (an uncommitted file) is dropped and removed.
    fn drop(&mut self) {
        self.tx = None;
        for h in self.workers.drain(..) {
            let _unused = h.join();
        }
        if let Some(h) = self.writer.take() {
            let _unused = h.join();
        }
    }
}
