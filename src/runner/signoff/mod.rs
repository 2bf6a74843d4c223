//! A run folder signed as the study's controlled document (its `signoff:` block,
//! [`crate::study::signoff`]; docs/SIGNOFF.md): the work of `wearwork sign` ([`sign`]:
//! the folder claimed, the rules kept, the signature added, then sealed and written with
//! the report rendered by the caller), of `verify` ([`verify`]: every check, each line
//! handed to the caller) and whether a signed folder's report may be written
//! ([`written`]). The record itself, read and checked, is the store's
//! ([`crate::runner::store::signoff`]).
//!
//! The rules a quality-assurance officer expects:
//!
//! * only a complete, unsharded run folder of a study with a `signoff:` block is signed
//!   (a shard, an unfinished run or a folder being written is refused);
//! * the role is one the block declares; roles sign in the declared order, each once;
//! * one person signs one role of a revision (names compared after NFKC, without
//!   invisible characters, case and extra spaces, and refused when they only look alike:
//!   [`crate::study::names`]); a role the block names a person for is signed by that
//!   person; a name or comment with an invisible or direction-changing character is
//!   refused;
//! * a folder whose files changed since the last signature is refused, naming the files;
//!   a folder holding a symbolic link, a FIFO, a device or a socket is refused;
//! * signing is serialised: the folder's lock is taken first (waiting up to
//!   [`crate::runner::store::signoff::LOCK_WAIT`] for another signer), then the record is
//!   read, checked and written under it, so two signers at once never lose a signature.
//!
//! Parts: `sign`, `verify`, `written` (none names another).

pub mod sign;
pub mod verify;
pub mod written;

pub use sign::{Pending, SignRequest, begin, finish};
pub use verify::{Trusted, VerifyIo, VerifyOptions, verify};
pub use written::check_report_may_be_written;
