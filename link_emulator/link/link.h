#pragma once
// The link model library (tp_link) in one include: profiles, channels, stats, in-memory link.

#include "link_emulator/link/channel.h"
#include "link_emulator/link/gateway.h"
#include "link_emulator/link/in_memory_link.h"
#include "common/link_profile/link_profile.h"
#include "link_emulator/link/stats.h"
