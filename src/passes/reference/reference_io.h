// Reference pass interface (reference_pass.cpp, reference.rgen): the push constants of
// ../indirect/indirect_io.h, and its own set: the running sum of the samples (rgba32f); the mean
// goes to the G-buffer colour target.
#ifndef RESTIR_REFERENCE_IO_H
#define RESTIR_REFERENCE_IO_H
#include "passes/indirect/indirect_io.h"

RT_BEGIN_NAMESPACE

RT_CONST uint kReferenceBindingSum = 0u;  // rgba32f: running sum of the samples (a = count)

// Samples per pixel and dispatch are chosen so one dispatch traces about this many paths
// (lavapipe and GPU drivers both dislike multi-second submits), at most kMaxReferenceBatch.
RT_CONST uint kReferencePathsPerDispatch = 262144u;
RT_CONST uint kMaxReferenceBatch = 64u;

RT_END_NAMESPACE
#endif
