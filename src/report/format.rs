//! Numbers in words: the one formatting of a value in the report's tables and sentences
//! ([`crate::analysis::words::num`], which the analysis' own words use too; never NaN or
//! inf: a value that is not finite is a dash).

pub(super) use crate::analysis::words::num as g;
