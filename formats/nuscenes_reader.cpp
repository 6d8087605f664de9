#include "formats/nuscenes_reader.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <unordered_set>

#include "predictor/errors.hpp"
#include "predictor/validation.hpp"

namespace trajfuse {

namespace {

struct SampleLinks {
  Token scene, prev, next;
};

[[noreturn]] void fail_at(const NuScenesData& d, const std::string& table, const Token& token,
                          const std::string& what) {
  throw InputError(table_path(d.version_dir, table) + ": table '" + table + "', token " + token.hex() + ": " +
                   what);
}

std::size_t table_slot(const std::string& table) {
  const auto& t = nuscenes_tables();
  return static_cast<std::size_t>(std::find(t.begin(), t.end(), table) - t.begin());
}

void stream(NuScenesData& d, const std::string& table, const std::function<void(const TableRecord&)>& each) {
  for_each_record(d.version_dir, table, [&](const TableRecord& r) {
    ++d.record_counts[table_slot(table)];
    each(r);
  });
}

template <class Map>
void insert_unique(Map& map, const TableRecord& r, typename Map::mapped_type value) {
  if (!map.emplace(r.token(), std::move(value)).second) r.fail("token", "is repeated within the table");
}

// Walks each scene's key frames from first_sample_token along next.
void order_keyframes(NuScenesData& d, const std::unordered_map<Token, SampleLinks, TokenHash>& links,
                     const std::vector<std::pair<Token, Token>>& first_last) {
  for (std::uint32_t s = 0; s < d.scenes.size(); ++s) {
    NuScene& scene = d.scenes[s];
    Token at = first_last[s].first;
    Token prev;
    while (!at.null()) {
      const auto it = links.find(at);
      if (it == links.end()) {
        fail_at(d, "scene", scene.token, "key frame chain reaches sample " + at.hex() + ", which is not in table 'sample'");
      }
      if (it->second.scene != scene.token) {
        fail_at(d, "sample", at, "belongs to scene " + it->second.scene.hex() + " but is in the chain of scene " +
                                     scene.token.hex());
      }
      if (it->second.prev != prev) fail_at(d, "sample", at, "field 'prev' does not point at the previous key frame");
      if (scene.keyframes.size() > links.size()) fail_at(d, "scene", scene.token, "key frame chain is a cycle");
      scene.keyframes.push_back(at);
      d.samples[at] = NuSampleRef{s, static_cast<std::uint32_t>(scene.keyframes.size() - 1)};
      prev = at;
      at = it->second.next;
    }
    if (scene.keyframes.empty() || scene.keyframes.back() != first_last[s].second) {
      fail_at(d, "scene", scene.token, "key frame chain does not end at last_sample_token " + first_last[s].second.hex());
    }
  }
  for (const auto& [token, l] : links) {
    if (d.samples.find(token) == d.samples.end()) {
      fail_at(d, "sample", token, "is not on its scene's key frame chain (scene " + l.scene.hex() + ")");
    }
  }
}

// Every prev/next points at an annotation that points back; chains start at
// a head (prev ""), stay in one scene and move forward in time; a chain
// without a head is a cycle.
void validate_chains(const NuScenesData& d) {
  auto find = [&](const Token& t) -> const NuAnnotation* {
    const auto it = d.annotation_index.find(t);
    return it == d.annotation_index.end() ? nullptr : &d.annotations[it->second];
  };
  for (const NuAnnotation& a : d.annotations) {
    for (const auto& [field, link] : {std::pair<const char*, Token>{"prev", a.prev}, {"next", a.next}}) {
      if (link.null()) continue;
      const NuAnnotation* b = find(link);
      if (b == nullptr) {
        fail_at(d, "sample_annotation", a.token,
                std::string("field '") + field + "' names " + link.hex() + ", which is not in table 'sample_annotation'");
      }
      const Token back = std::string(field) == "next" ? b->prev : b->next;
      if (back != a.token) {
        fail_at(d, "sample_annotation", a.token,
                std::string("field '") + field + "' names " + link.hex() + ", which does not link back");
      }
      if (b->instance != a.instance) {
        fail_at(d, "sample_annotation", a.token, std::string("field '") + field + "' names " + link.hex() +
                                                     " of another instance");
      }
    }
  }
  std::vector<bool> visited(d.annotations.size(), false);
  for (std::size_t i = 0; i < d.annotations.size(); ++i) {
    if (!d.annotations[i].prev.null()) continue;
    const NuAnnotation* a = &d.annotations[i];
    visited[i] = true;
    while (!a->next.null()) {
      const std::uint32_t j = d.annotation_index.at(a->next);
      const NuAnnotation* b = &d.annotations[j];
      if (b->scene != a->scene || b->frame <= a->frame) {
        fail_at(d, "sample_annotation", b->token, "follows " + a->token.hex() +
                                                      " in its chain but is not later in the same scene");
      }
      visited[j] = true;
      a = b;
    }
  }
  for (std::size_t i = 0; i < d.annotations.size(); ++i) {
    if (!visited[i]) {
      fail_at(d, "sample_annotation", d.annotations[i].token, "the prev/next chain through it is a cycle");
    }
  }
}

}  // namespace

double quaternion_yaw(double w, double x, double y, double z) {
  return std::atan2(2.0 * (w * z + x * y), 1.0 - 2.0 * (y * y + z * z));
}

NuScenesData read_nuscenes(const std::string& dataroot, const std::string& version,
                           const NuScenesImportConfig& config) {
  NuScenesData d;
  d.version_dir = (std::filesystem::path(dataroot) / version).string();
  if (!std::filesystem::is_directory(d.version_dir)) {
    throw InputError(d.version_dir + ": no such folder (--dataroot holds one folder per --version)");
  }

  std::unordered_map<Token, std::uint16_t, TokenHash> category_index;
  stream(d, "category", [&](const TableRecord& r) {
    insert_unique(category_index, r, static_cast<std::uint16_t>(d.categories.size()));
    d.categories.push_back(r.string_field("name"));
  });
  std::unordered_map<Token, bool, TokenHash> attribute_excluded;
  stream(d, "attribute", [&](const TableRecord& r) {
    const std::string name = r.string_field("name");
    const auto& ex = config.excluded_attributes;
    insert_unique(attribute_excluded, r, std::find(ex.begin(), ex.end(), name) != ex.end());
  });
  std::unordered_map<Token, std::uint16_t, TokenHash> instance_category;
  stream(d, "instance", [&](const TableRecord& r) {
    const Token c = r.token_field("category_token");
    const auto it = category_index.find(c);
    if (it == category_index.end()) r.fail("category_token", "names " + c.hex() + ", which is not in table 'category'");
    insert_unique(instance_category, r, it->second);
  });
  std::unordered_map<Token, std::string, TokenHash> log_location;
  stream(d, "log", [&](const TableRecord& r) { insert_unique(log_location, r, r.string_field("location")); });

  std::vector<std::pair<Token, Token>> first_last;
  std::unordered_set<Token, TokenHash> scene_tokens;
  stream(d, "scene", [&](const TableRecord& r) {
    if (!scene_tokens.insert(r.token()).second) r.fail("token", "is repeated within the table");
    NuScene s;
    s.token = r.token();
    s.name = r.string_field("name");
    const Token log = r.token_field("log_token");
    const auto it = log_location.find(log);
    if (it == log_location.end()) r.fail("log_token", "names " + log.hex() + ", which is not in table 'log'");
    s.location = it->second;
    first_last.emplace_back(r.token_field("first_sample_token"), r.token_field("last_sample_token"));
    d.scenes.push_back(std::move(s));
  });

  {
    std::unordered_map<Token, SampleLinks, TokenHash> links;
    stream(d, "sample", [&](const TableRecord& r) {
      SampleLinks l{r.token_field("scene_token"), r.optional_token_field("prev"), r.optional_token_field("next")};
      if (scene_tokens.find(l.scene) == scene_tokens.end()) {
        r.fail("scene_token", "names " + l.scene.hex() + ", which is not in table 'scene'");
      }
      (void)r.integer("timestamp");
      insert_unique(links, r, l);
    });
    order_keyframes(d, links, first_last);
  }

  std::unordered_map<Token, std::string, TokenHash> sensor_channel;
  stream(d, "sensor", [&](const TableRecord& r) { insert_unique(sensor_channel, r, r.string_field("channel")); });
  std::unordered_map<Token, bool, TokenHash> calibrated_is_ego_channel;
  stream(d, "calibrated_sensor", [&](const TableRecord& r) {
    const Token s = r.token_field("sensor_token");
    const auto it = sensor_channel.find(s);
    if (it == sensor_channel.end()) r.fail("sensor_token", "names " + s.hex() + ", which is not in table 'sensor'");
    insert_unique(calibrated_is_ego_channel, r, it->second == config.ego_channel);
  });

  // Key frame -> ego pose token, as the devkit's sample['data'][channel].
  std::unordered_map<Token, Token, TokenHash> keyframe_pose;
  stream(d, "sample_data", [&](const TableRecord& r) {
    const Token cs = r.token_field("calibrated_sensor_token");
    const auto it = calibrated_is_ego_channel.find(cs);
    if (it == calibrated_is_ego_channel.end()) {
      r.fail("calibrated_sensor_token", "names " + cs.hex() + ", which is not in table 'calibrated_sensor'");
    }
    if (!it->second || !r.boolean("is_key_frame")) return;
    const Token sample = r.token_field("sample_token");
    if (d.samples.find(sample) == d.samples.end()) {
      r.fail("sample_token", "names " + sample.hex() + ", which is not in table 'sample'");
    }
    if (!keyframe_pose.emplace(sample, r.token_field("ego_pose_token")).second) {
      r.fail("sample_token", "has a second key-frame " + config.ego_channel + " record for sample " + sample.hex());
    }
  });
  std::unordered_map<Token, NuPose, TokenHash> poses;
  {
    std::unordered_set<Token, TokenHash> wanted;
    for (const auto& [sample, pose] : keyframe_pose) wanted.insert(pose);
    stream(d, "ego_pose", [&](const TableRecord& r) {
      if (wanted.find(r.token()) == wanted.end()) return;
      const auto t = r.numbers<3>("translation");
      const auto q = r.numbers<4>("rotation");
      try {
        check_track_row(t[0], t[1], std::nullopt, std::nullopt, std::nullopt, std::nullopt);
      } catch (const InputError& e) {
        r.fail("translation", e.what());
      }
      insert_unique(poses, r, NuPose{t[0], t[1], quaternion_yaw(q[0], q[1], q[2], q[3])});
    });
  }
  for (NuScene& scene : d.scenes) {
    for (const Token& k : scene.keyframes) {
      const auto it = keyframe_pose.find(k);
      if (it == keyframe_pose.end()) {
        fail_at(d, "sample", k, "has no key-frame " + config.ego_channel + " record in table 'sample_data' (ego pose)");
      }
      const auto p = poses.find(it->second);
      if (p == poses.end()) {
        fail_at(d, "sample_data", k, "ego_pose_token " + it->second.hex() + " of sample " + k.hex() +
                                         " is not in table 'ego_pose'");
      }
      scene.ego.push_back(p->second);
    }
  }

  stream(d, "sample_annotation", [&](const TableRecord& r) {
    NuAnnotation a;
    a.token = r.token();
    const Token sample = r.token_field("sample_token");
    const auto s = d.samples.find(sample);
    if (s == d.samples.end()) r.fail("sample_token", "names " + sample.hex() + ", which is not in table 'sample'");
    a.scene = s->second.scene;
    a.frame = s->second.frame;
    a.instance = r.token_field("instance_token");
    const auto inst = instance_category.find(a.instance);
    if (inst == instance_category.end()) {
      r.fail("instance_token", "names " + a.instance.hex() + ", which is not in table 'instance'");
    }
    a.category = inst->second;
    for (const Token& t : r.token_list("attribute_tokens")) {
      const auto at = attribute_excluded.find(t);
      if (at == attribute_excluded.end()) {
        r.fail("attribute_tokens", "names " + t.hex() + ", which is not in table 'attribute'");
      }
      a.excluded_attribute = a.excluded_attribute || at->second;
    }
    a.prev = r.optional_token_field("prev");
    a.next = r.optional_token_field("next");
    const auto t = r.numbers<3>("translation");
    const auto size = r.numbers<3>("size");
    const auto q = r.numbers<4>("rotation");
    try {
      // The track-row checks of every importer (predictor/validation.hpp).
      check_track_row(t[0], t[1], std::nullopt, std::nullopt, size[1], size[0]);
    } catch (const InputError& e) {
      r.fail("translation/size", e.what());
    }
    a.x = t[0];
    a.y = t[1];
    a.yaw = quaternion_yaw(q[0], q[1], q[2], q[3]);
    a.width = static_cast<float>(size[0]);
    a.length = static_cast<float>(size[1]);
    if (!d.annotation_index.emplace(a.token, static_cast<std::uint32_t>(d.annotations.size())).second) {
      r.fail("token", "is repeated within the table");
    }
    d.annotations.push_back(a);
  });
  validate_chains(d);
  return d;
}

}  // namespace trajfuse
