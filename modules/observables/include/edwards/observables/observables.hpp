#pragma once
// Every observable of the module, for programs that offer them all.
#include "edwards/observables/any_observable.hpp"
#include "edwards/observables/coordination.hpp"
#include "edwards/observables/energy.hpp"
#include "edwards/observables/kinetic_temperature.hpp"
#include "edwards/observables/msd.hpp"
#include "edwards/observables/observable.hpp"
#include "edwards/observables/observable_set.hpp"
#include "edwards/observables/pressure_tensor.hpp"
#include "edwards/observables/response.hpp"
#include "edwards/observables/velocity_profile.hpp"
