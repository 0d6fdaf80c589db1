#pragma once
// Everything in draftlab::stats.
#include "draftlab/stats/dataset.hpp"
#include "draftlab/stats/glm.hpp"
#include "draftlab/stats/measured.hpp"
#include "draftlab/stats/normality.hpp"
#include "draftlab/stats/paired_t.hpp"
#include "draftlab/stats/regression.hpp"
#include "draftlab/stats/replicate_noise.hpp"
#include "draftlab/stats/tables.hpp"
