// Person and mover motion over time: scripts expanded into timed segments, evaluated at any t.
#pragma once

#include <string>
#include <vector>

#include "persontrack/sim/scenario.h"

namespace persontrack::sim {

// Joint angles in radians; 0 is standing straight with arms hanging. Index 0 left, 1 right.
struct Joints {
    double hip_flex[2] = {0, 0};       // thigh forward
    double hip_abd[2] = {0, 0};        // thigh outward
    double knee_flex[2] = {0, 0};      // shin backward relative to thigh
    double shoulder_flex[2] = {0, 0};  // upper arm forward/up (pi = straight up)
    double shoulder_abd[2] = {0, 0};   // upper arm sideways (pi/2 = horizontal)
    double elbow_flex[2] = {0, 0};     // forearm forward relative to upper arm
    double torso_pitch = 0;            // lean forward
    double torso_roll = 0;             // lean to the left
    double lift = 0;                   // whole body above the floor (jumps), metres
};

struct BodyState {
    bool present = false;
    double x = 0, y = 0;  // room coordinates of the pelvis footprint
    double heading = 0;   // radians, room frame
    Joints joints;
    std::string pose = "stand";  // truth label
    int carrying = -1;           // index into Scenario::props, or -1
};

struct Segment {
    ActionKind kind = ActionKind::Stand;
    double t0 = 0, t1 = 0;
    P2 p0{0, 0}, p1{0, 0};
    double h0 = 0, h1 = 0;  // headings (rad)
    double s0 = 0;          // distance walked before this segment (gait phase)
    double speed = 0;
    int count = 1;
    std::string direction;
    int prop = -1;
    bool carrying = false;  // a prop is held during this segment
};

struct PersonTimeline {
    const PersonSpec* spec = nullptr;
    std::vector<Segment> segments;
};

// Where a prop is at time t: held by a person (holder >= 0) or resting at (x, y).
struct PropEvent {
    double t = 0;
    int prop = 0;
    int holder = -1;  // person index (into Scenario::persons), -1 = put down
    P2 at{0, 0};
};

struct Timeline {
    std::vector<PersonTimeline> persons;
    std::vector<PropEvent> prop_events;  // sorted by time
};

// Throws ScenarioError naming the action line for impossible scripts (placing an unheld prop).
Timeline build_timeline(const Scenario& scenario);

BodyState person_state(const PersonTimeline& person, double t);

struct PropState {
    int holder = -1;
    P2 at{0, 0};
};
PropState prop_state(const Scenario& scenario, const Timeline& timeline, int prop, double t);

struct MoverState {
    double x = 0, y = 0, heading = 0;  // cart/chair: footprint centre; door: hinge, panel angle
    bool moving = false;
};
MoverState mover_state(const MoverSpec& mover, double t);

}  // namespace persontrack::sim
