/* A client of walk-server in plain C, written from docs/DDS.md alone, as a ROS 2 node would talk:
 * ROS 2 naming (topic /<robot>/request/route = DDS rt/<robot>/request/route, message walk/msg/Route =
 * DDS type walk::msg::dds_::Route_) and ROS 2's default QoS on every request writer and status
 * reader (reliable, keep last 10, volatile, automatic liveliness with an infinite lease); the state
 * with ROS 2's sensor-data QoS (best effort, keep last 5), as docs/DDS.md says it must.
 *
 *   walk-route-c ROBOT DOMAIN DX     walks a route DX metres ahead of where the robot stands;
 *                                    exit 0 when it completed with the feet within 5 cm of the goal
 * DDS stays on loopback (the configuration of docs/DDS.md). */
#include <dds/dds.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "walk_msgs.h"

static const char* kLoopback =
    "<CycloneDDS xmlns=\"https://cdds.io/config\"><Domain Id=\"any\">"
    "<General><Interfaces><NetworkInterface name=\"lo\"/></Interfaces><AllowMulticast>false</AllowMulticast></General>"
    "<Discovery><ParticipantIndex>auto</ParticipantIndex><MaxAutoParticipantIndex>20</MaxAutoParticipantIndex>"
    "<Peers><Peer address=\"127.0.0.1\"/></Peers></Discovery></Domain></CycloneDDS>";

static double now_s(void) {
  struct timespec t;
  clock_gettime(CLOCK_MONOTONIC, &t);
  return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

/* rclcpp's rmw_qos_profile_default: reliable, keep last 10, volatile, liveliness automatic with an
 * infinite lease, no deadline, no lifespan. */
static dds_qos_t* ros_default_qos(void) {
  dds_qos_t* q = dds_create_qos();
  dds_qset_reliability(q, DDS_RELIABILITY_RELIABLE, DDS_MSECS(100));
  dds_qset_history(q, DDS_HISTORY_KEEP_LAST, 10);
  dds_qset_durability(q, DDS_DURABILITY_VOLATILE);
  dds_qset_liveliness(q, DDS_LIVELINESS_AUTOMATIC, DDS_INFINITY);
  dds_qset_deadline(q, DDS_INFINITY);
  dds_qset_lifespan(q, DDS_INFINITY);
  return q;
}

/* rmw_qos_profile_sensor_data: best effort, keep last 5, volatile. */
static dds_qos_t* ros_sensor_qos(void) {
  dds_qos_t* q = ros_default_qos();
  dds_qset_reliability(q, DDS_RELIABILITY_BEST_EFFORT, 0);
  dds_qset_history(q, DDS_HISTORY_KEEP_LAST, 5);
  return q;
}

static dds_entity_t topic(dds_entity_t pp, const dds_topic_descriptor_t* d, const char* robot, const char* name) {
  char full[256];
  snprintf(full, sizeof full, "rt/%s/%s", robot, name);
  return dds_create_topic(pp, d, full, NULL, NULL);
}

/* The newest state sample within timeout_s; 0 on success. */
static int latest_state(dds_entity_t reader, double timeout_s, double feet_xy[2]) {
  const double end = now_s() + timeout_s;
  int got = 0;
  while (now_s() < end) {
    void* samples[5] = {0};
    dds_sample_info_t infos[5];
    const int n = dds_take(reader, samples, infos, 5, 5);
    for (int i = 0; i < n; ++i) {
      if (!infos[i].valid_data) continue;
      const walk_msg_dds__RobotState_* s = samples[i];
      feet_xy[0] = 0.5 * (s->sole[0].position[0] + s->sole[1].position[0]);
      feet_xy[1] = 0.5 * (s->sole[0].position[1] + s->sole[1].position[1]);
      got = 1;
    }
    if (n > 0) dds_return_loan(reader, samples, n);
    if (got) return 0;
    dds_sleepfor(DDS_MSECS(10));
  }
  return 1;
}

int main(int argc, char** argv) {
  if (argc != 4) {
    fprintf(stderr, "usage: walk-route-c ROBOT DOMAIN DX\n");
    return 2;
  }
  const char* robot = argv[1];
  const dds_domainid_t domain = (dds_domainid_t)atoi(argv[2]);
  const double dx = atof(argv[3]);
  if (dds_create_domain(domain, kLoopback) < 0) return 3;
  const dds_entity_t pp = dds_create_participant(domain, NULL, NULL);
  if (pp < 0) return 3;

  dds_qos_t* ros = ros_default_qos();
  dds_qos_t* sensor = ros_sensor_qos();
  const dds_entity_t w_route = dds_create_writer(pp, topic(pp, &walk_msg_dds__Route__desc, robot, "request/route"), ros, NULL);
  const dds_entity_t r_reply = dds_create_reader(pp, topic(pp, &walk_msg_dds__Reply__desc, robot, "reply"), ros, NULL);
  const dds_entity_t r_walking =
      dds_create_reader(pp, topic(pp, &walk_msg_dds__WalkingStatus__desc, robot, "status/walking"), ros, NULL);
  const dds_entity_t r_state = dds_create_reader(pp, topic(pp, &walk_msg_dds__RobotState__desc, robot, "state"), sensor, NULL);
  dds_delete_qos(ros);
  dds_delete_qos(sensor);
  if (w_route < 0 || r_reply < 0 || r_walking < 0 || r_state < 0) {
    fprintf(stderr, "walk-route-c: creating the writer or readers failed\n");
    return 3;
  }

  /* The server's route reader and reply writer must match this writer's and reader's ROS QoS. */
  const double t0 = now_s();
  dds_publication_matched_status_t pm;
  dds_subscription_matched_status_t sm;
  for (;;) {
    dds_get_publication_matched_status(w_route, &pm);
    dds_get_subscription_matched_status(r_reply, &sm);
    if (pm.current_count > 0 && sm.current_count > 0) break;
    if (now_s() - t0 > 20.0) {
      fprintf(stderr, "walk-route-c: no match within 20 s (route writer matched %u, reply reader %u)\n",
              pm.current_count, sm.current_count);
      return 4;
    }
    dds_sleepfor(DDS_MSECS(10));
  }
  printf("walk-route-c: route writer (ROS 2 default QoS) matched %u reader(s), reply reader %u writer(s)\n",
         pm.current_count, sm.current_count);

  double feet[2];
  if (latest_state(r_state, 10.0, feet) != 0) {
    fprintf(stderr, "walk-route-c: no state within 10 s\n");
    return 5;
  }
  const double goal[2] = {feet[0] + dx, feet[1]};

  walk_msg_dds__Waypoint_ waypoint = {goal[0], goal[1], 0.0};
  walk_msg_dds__Route_ route;
  memset(&route, 0, sizeof route);
  route.header.client_id = "walk-route-c";
  route.header.seq = 1;
  route.waypoints._buffer = &waypoint;
  route.waypoints._length = 1;
  route.waypoints._maximum = 1;
  route.execution_mode = 0; /* override */
  route.step_length = 0.0;  /* the robot's default */
  if (dds_write(w_route, &route) != DDS_RETCODE_OK) return 6;

  /* The reply (client id and seq repeated) and then the walk's end on status/walking. */
  int replied = 0, completed = 0;
  const double t1 = now_s();
  while (!completed && now_s() - t1 < 120.0) {
    void* samples[10] = {0};
    dds_sample_info_t infos[10];
    int n = dds_take(r_reply, samples, infos, 10, 10);
    for (int i = 0; i < n; ++i) {
      const walk_msg_dds__Reply_* r = samples[i];
      if (!infos[i].valid_data || strcmp(r->client_id, "walk-route-c") != 0 || r->seq != 1) continue;
      if (!r->accepted) {
        fprintf(stderr, "walk-route-c: route refused: %s\n", r->reason);
        return 7;
      }
      replied = 1;
    }
    if (n > 0) dds_return_loan(r_reply, samples, n);
    n = dds_take(r_walking, samples, infos, 10, 10);
    for (int i = 0; i < n; ++i) {
      const walk_msg_dds__WalkingStatus_* s = samples[i];
      if (!infos[i].valid_data || !replied) continue;
      if (s->status == 1) completed = 1;                                  /* completed */
      if (s->status == 5 || s->status == 7 || s->status == 4) {           /* fell, failed, aborted */
        fprintf(stderr, "walk-route-c: walk ended with status %u: %s\n", s->status, s->detail);
        dds_return_loan(r_walking, samples, n);
        return 8;
      }
    }
    if (n > 0) dds_return_loan(r_walking, samples, n);
    dds_sleepfor(DDS_MSECS(5));
  }
  if (!completed) {
    fprintf(stderr, "walk-route-c: the walk did not complete within 120 s (reply %s)\n", replied ? "received" : "missing");
    return 9;
  }
  dds_sleepfor(DDS_MSECS(200));
  if (latest_state(r_state, 10.0, feet) != 0) return 5;
  const double err = hypot(feet[0] - goal[0], feet[1] - goal[1]);
  printf("walk-route-c: completed, feet at (%.3f, %.3f), goal (%.3f, %.3f), %.3f m off\n", feet[0], feet[1], goal[0],
         goal[1], err);
  dds_delete(pp);
  return err < 0.05 ? 0 : 10;
}
