//! (in progress)
use crate::error::Error;
use crate::evidence::Evidence;

pub fn checks() -> Result<Vec<Evidence>, Error> {
    Ok(Vec::new())
}
