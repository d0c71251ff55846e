//! Two helper threads so that a long record streams at the speed of its
//! slowest stage rather than the sum of all three: one thread parses the
//! input, the main thread runs the model, one thread formats and writes.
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

/// A sink whose `write` hands items to a thread that consumes them.
pub struct WriteBehind<T: Send + 'static, R: Send + 'static> {
    tx: Option<SyncSender<Vec<T>>>,
    batch: Vec<T>,
    handle: Option<JoinHandle<Result<R>>>,
}

impl<T: Send + 'static, R: Send + 'static> WriteBehind<T, R> {
    /// Starts the writer thread: `consume` receives every item in order and
    /// `finish` turns the consumer's state into the result returned by
    /// [`WriteBehind::finish`].
    pub fn spawn<S, C, F>(mut state: S, mut consume: C, finish: F) -> WriteBehind<T, R>
    where
        S: Send + 'static,
        C: FnMut(&mut S, &T) -> Result<()> + Send + 'static,
        F: FnOnce(S) -> Result<R> + Send + 'static,
    {
        let (tx, rx) = sync_channel::<Vec<T>>(DEPTH);
        let handle = std::thread::spawn(move || {
            for batch in rx {
                for item in &batch {
                    consume(&mut state, item)?;
                }
            }
            finish(state)
        });
        WriteBehind {
            tx: Some(tx),
            batch: Vec::with_capacity(BATCH),
            handle: Some(handle),
        }
    }

    /// Queues one item.
    pub fn write(&mut self, item: T) -> Result<()> {
        self.batch.push(item);
        if self.batch.len() == BATCH {
            self.flush_batch()?;
        }
        Ok(())
    }

    fn flush_batch(&mut self) -> Result<()> {
        let full = std::mem::replace(&mut self.batch, Vec::with_capacity(BATCH));
        let sent = self.tx.as_ref().map(|tx| tx.send(full).is_ok());
        if sent == Some(true) {
            Ok(())
        } else {
            // The writer stopped early: its own error says why.
            Err(self
                .join()
                .err()
                .unwrap_or_else(|| anyhow!("the output thread stopped")))
        }
    }

    fn join(&mut self) -> Result<R> {
        self.tx = None;
        match self.handle.take() {
            Some(h) => h
                .join()
                .map_err(|_| anyhow!("the output thread panicked"))?,
            None => Err(anyhow!("the output thread already finished")),
        }
    }

    /// Sends what is left, waits for the writer and returns its result.
    pub fn finish(mut self) -> Result<R> {
        if !self.batch.is_empty() {
            self.flush_batch()?;
        }
        self.join()
    }
}

impl<T: Send + 'static, R: Send + 'static> Drop for WriteBehind<T, R> {
    /// On an early return (an error upstream) the writer thread is stopped
    /// and joined, so that what it holds, an uncommitted output file above
    /// all, is dropped (and removed) before the process exits.
    fn drop(&mut self) {
        self.tx = None;
        if let Some(h) = self.handle.take() {
            // Its result is of no use any more: the run already failed.
            let _unused = h.join();
        }
    }
}
