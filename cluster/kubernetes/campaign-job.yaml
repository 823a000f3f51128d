# A walk-sim campaign as a Kubernetes indexed Job: one pod per shard (docs/SCENARIOS.md
# "Campaigns on a cluster"). walk-sim reads its shard from JOB_COMPLETION_INDEX (set by the Job
# controller in Indexed mode) of WALK_SHARD_COUNT (keep it equal to `completions`). A pod that
# fails is retried for its index (backoffLimitPerIndex); every pod writes /out/shard-I-of-N.json
# into the shared volume, then `walk-sim campaign-merge /out` merges them.
#
#   kubectl create configmap walk-campaign --from-file=campaign.yaml=scenarios/campaigns/small_200.yaml
#   kubectl apply -f cluster/kubernetes/campaign-job.yaml
#   kubectl wait --for=condition=complete job/walk-campaign --timeout=2h
#
# The image: any image with humanoid-walk installed (the .deb of docs/INSTALL.md: walk-sim on PATH,
# its data in /usr/share/humanoid_walk).
apiVersion: batch/v1
kind: Job
metadata:
  name: walk-campaign
spec:
  completionMode: Indexed
  completions: 4
  parallelism: 4
  backoffLimitPerIndex: 2
  template:
    spec:
      restartPolicy: Never
      containers:
        - name: walk-sim
          image: humanoid-walk:latest
          command: ["walk-sim", "campaign", "/campaign/campaign.yaml", "--out", "/out"]
          env:
            - name: WALK_SHARD_COUNT
              value: "4"   # = completions
          resources:
            requests: {cpu: "1", memory: 1Gi}
            limits: {cpu: "1", memory: 1Gi}
          volumeMounts:
            - {name: campaign, mountPath: /campaign, readOnly: true}
            - {name: out, mountPath: /out}
      volumes:
        - name: campaign
          configMap: {name: walk-campaign}
        - name: out
          persistentVolumeClaim: {claimName: walk-campaign-out}   # ReadWriteMany, shared by the pods
