// Alias-method sampling (Walker 1977; Vose 1991): O(1) selection of an index with
// probability proportional to its weight. The table is built on the CPU
// (scene/light_list.cpp, buildAliasTable) and read by the shaders.
#ifndef RESTIR_ALIAS_TABLE_H
#define RESTIR_ALIAS_TABLE_H
#include "shared_defs.h"

RT_BEGIN_NAMESPACE

// 16 bytes. Entry i belongs to item i.
struct AliasEntry {
  float threshold;  // keep item i when the second random number is below this, else take alias
  uint alias;       // the other item sharing bucket i
  float pdf;        // item i's own selection probability (weight_i / sum of weights)
  float aliasPdf;   // the pdf of item `alias` (a copy of its entry's), so a draw reads one entry
};

// The bucket drawn by the first random number u0 in [0,1) among `count` buckets.
RT_FN uint aliasBucket(float u0, uint count) { return min(uint(u0 * float(count)), count - 1u); }

// The item chosen from bucket `bucket` (whose entry is `e`) by the second random number u1.
RT_FN uint aliasResolve(uint bucket, AliasEntry e, float u1) { return u1 < e.threshold ? bucket : e.alias; }

// The selection probability of the item aliasResolve(bucket, e, u1) chose, from the same entry.
RT_FN float aliasResolvedPdf(AliasEntry e, float u1) { return u1 < e.threshold ? e.pdf : e.aliasPdf; }

RT_END_NAMESPACE
#endif
