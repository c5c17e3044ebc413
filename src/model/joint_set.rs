//! Sets of joints by index (0-based), of any size: [`JointMask`] owns its bits, [`JointSet`] is
//! the `Copy` view that the algorithms take (ABA's held joints) without allocating.

/// An owned set of joint indices (0-based): one bit per joint in 64-bit words (word k holds the
/// indices 64k … 64k + 63), so it holds any number of joints. Inserting below the largest index
/// already held does not allocate; the words never end in a zero word (so `==` compares the sets).
#[derive(Clone, Debug, Default, PartialEq, Eq, Hash)]
pub struct JointMask {
    words: Vec<u64>,
}

impl JointMask {
    /// The empty set.
    pub fn new() -> JointMask {
        JointMask::default()
    }

    /// Adds joint `i`.
    pub fn insert(&mut self, i: usize) {
        let w = i / 64;
        if w >= self.words.len() {
            self.words.resize(w + 1, 0);
        }
        self.words[w] |= 1u64 << (i % 64);
    }

    /// Removes joint `i` (nothing when it is not a member).
    pub fn remove(&mut self, i: usize) {
        if let Some(w) = self.words.get_mut(i / 64) {
            *w &= !(1u64 << (i % 64));
        }
        while self.words.last() == Some(&0) {
            self.words.pop();
        }
    }

    /// Membership.
    #[inline]
    pub fn contains(&self, i: usize) -> bool {
        self.words
            .get(i / 64)
            .is_some_and(|w| (w >> (i % 64)) & 1 == 1)
    }

    /// Number of members.
    pub fn len(&self) -> usize {
        self.words.iter().map(|w| w.count_ones() as usize).sum()
    }

    /// True when empty.
    pub fn is_empty(&self) -> bool {
        self.words.is_empty()
    }

    /// The members in increasing order (no allocation).
    pub fn iter(&self) -> impl Iterator<Item = usize> + '_ {
        self.words.iter().enumerate().flat_map(|(k, &w)| {
            let mut w = w;
            std::iter::from_fn(move || {
                if w == 0 {
                    return None;
                }
                let b = w.trailing_zeros() as usize;
                w &= w - 1;
                Some(64 * k + b)
            })
        })
    }

    /// The set as the algorithms take it.
    pub fn as_set(&self) -> JointSet<'_> {
        JointSet::of_words(&self.words)
    }
}

impl FromIterator<usize> for JointMask {
    fn from_iter<I: IntoIterator<Item = usize>>(it: I) -> JointMask {
        let mut m = JointMask::new();
        for i in it {
            m.insert(i);
        }
        m
    }
}

/// A set of joint indices (0-based) as the algorithms take it (e.g. [`crate::dynamics::aba`]'s
/// held joints): `Copy`, allocation-free and of any size. Its members are the indices
/// `0..prefix` ([`JointSet::first`]) and those of a borrowed [`JointMask`]
/// ([`JointMask::as_set`]), less at most one index left out ([`JointSet::without`]: a ground
/// joint freed while the foot tips). The members below 64 are also folded into one word
/// ([`JointSet::low_word`]): [`JointSet::contains`] costs a shift there, and ABA keeps that word
/// in a register for a tree of at most 64 joints.
#[derive(Clone, Copy, Debug, Default)]
pub struct JointSet<'a> {
    /// The members below 64, one bit each (the prefix, the mask's first word, less `except`).
    low: u64,
    prefix: usize,
    words: &'a [u64],
    except: Option<usize>,
}

/// The members below 64 of `0..prefix` ∪ `words`, less `except`.
const fn low_word(prefix: usize, words: &[u64], except: Option<usize>) -> u64 {
    let p = if prefix >= 64 {
        u64::MAX
    } else {
        (1u64 << prefix) - 1
    };
    let w = match words.first() {
        Some(w) => *w,
        None => 0,
    };
    let x = match except {
        Some(e) if e < 64 => 1u64 << e,
        _ => 0,
    };
    (p | w) & !x
}

impl JointSet<'static> {
    /// The empty set.
    pub const EMPTY: JointSet<'static> = JointSet {
        low: 0,
        prefix: 0,
        words: &[],
        except: None,
    };

    /// Joints with indices `0..n` (any n).
    pub fn first(n: usize) -> JointSet<'static> {
        JointSet {
            low: low_word(n, &[], None),
            prefix: n,
            words: &[],
            except: None,
        }
    }
}

impl<'a> JointSet<'a> {
    /// The set of a mask's words.
    fn of_words(words: &'a [u64]) -> JointSet<'a> {
        JointSet {
            low: low_word(0, words, None),
            prefix: 0,
            words,
            except: None,
        }
    }

    /// The same set without joint `i` (a set leaves out one index at most: a second call
    /// replaces the first).
    pub fn without(self, i: usize) -> JointSet<'a> {
        JointSet {
            low: low_word(self.prefix, self.words, Some(i)),
            except: Some(i),
            ..self
        }
    }

    /// The members below 64, one bit each (bit i: index i).
    #[inline(always)]
    pub fn low_word(self) -> u64 {
        self.low
    }

    /// Membership.
    #[inline(always)]
    pub fn contains(self, i: usize) -> bool {
        if i < 64 {
            (self.low >> i) & 1 == 1
        } else {
            self.contains_high(i)
        }
    }

    /// Membership of an index ≥ 64.
    #[inline(never)]
    fn contains_high(self, i: usize) -> bool {
        (i < self.prefix
            || self
                .words
                .get(i / 64)
                .is_some_and(|w| (w >> (i % 64)) & 1 == 1))
            && self.except != Some(i)
    }

    /// Number of members.
    pub fn len(self) -> usize {
        let mut n = self.low.count_ones() as usize + self.prefix.saturating_sub(64);
        // The mask's bits from 64 on that the prefix does not cover.
        for (k, &w) in self.words.iter().enumerate().skip(1) {
            let w = match self.prefix.checked_sub(64 * k) {
                Some(s) if s >= 64 => 0,
                Some(s) => w & (u64::MAX << s),
                None => w,
            };
            n += w.count_ones() as usize;
        }
        match self.except {
            Some(e)
                if e >= 64
                    && JointSet {
                        except: None,
                        ..self
                    }
                    .contains(e) =>
            {
                n - 1
            }
            _ => n,
        }
    }

    /// True when empty.
    pub fn is_empty(self) -> bool {
        self.len() == 0
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A set holds joint indices past one 64-bit word (a robot of any size).
    #[test]
    fn a_joint_set_holds_indices_past_63() {
        let m: JointMask = [3, 64, 70, 200].into_iter().collect();
        assert_eq!(m.len(), 4);
        assert_eq!(m.iter().collect::<Vec<_>>(), vec![3, 64, 70, 200]);
        let s = m.as_set();
        for i in 0..260 {
            assert_eq!(s.contains(i), [3, 64, 70, 200].contains(&i), "{i}");
        }
        assert_eq!(s.len(), 4);
        let t = s.without(70);
        assert!(!t.contains(70) && t.contains(64) && t.contains(200));
        assert_eq!(t.len(), 3);
        let f = JointSet::first(100);
        assert!(f.contains(0) && f.contains(64) && f.contains(99) && !f.contains(100));
        assert_eq!(f.len(), 100);
        assert_eq!(f.without(99).len(), 99);
        assert!(JointSet::EMPTY.is_empty() && !JointSet::EMPTY.contains(0));
        let g = f.without(3);
        assert!(!g.contains(3) && g.contains(2) && g.contains(70) && g.len() == 99);
        let g = g.without(80);
        assert!(
            g.contains(3) && !g.contains(80) && g.len() == 99,
            "a second call replaces"
        );
        let low: JointMask = (0..6).collect();
        let t = low.as_set().without(1);
        assert_eq!(
            (0..70).filter(|&i| t.contains(i)).collect::<Vec<_>>(),
            [0, 2, 3, 4, 5]
        );
        assert_eq!(t.len(), 5);
        let mut r = m.clone();
        r.remove(200);
        r.remove(70);
        r.remove(64);
        assert_eq!(r, [3].into_iter().collect());
        assert!(!r.contains(64) && r.contains(3));
    }
}
