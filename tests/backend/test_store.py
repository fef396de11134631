"""The job store on its own: life cycle, restart recovery, reuse, pruning."""

import json
import time
import zlib

from backend.jobs.store import INTERRUPTED, REQUEUED, JobStore, result_text


def new(store: JobStore, h: str = "h") -> str:
    return store.create("kinetostatic", "{}", "{}", h).id


def test_life_cycle_and_claim_order(tmp_path):
    store = JobStore(tmp_path / "jobs.sqlite")
    first, second = new(store), new(store)
    job = store.claim_next()
    assert job.id == first and job.status == "running" and job.attempts == 1
    assert store.finish(first, "succeeded", "", zlib.compress(b"{}"), {"run_s": 0.1})
    assert not store.finish(first, "failed", "late")  # only a running job can finish
    assert store.get(first).status == "succeeded" and store.get(first).has_result
    assert store.claim_next().id == second and store.claim_next() is None


def test_cancel_queued_running_and_finished(tmp_path):
    store = JobStore(tmp_path / "jobs.sqlite")
    running, queued = new(store), new(store)
    store.claim_next()
    before, job = store.cancel(queued)
    assert before == "queued" and job.status == "cancelled"
    before, job = store.cancel(running)
    assert before == "running" and job.status == "cancelled" and job.message == "cancelled by request"
    assert not store.finish(running, "succeeded", "")  # a result arriving after cancellation is dropped
    assert store.cancel(running)[1].status == "cancelled"
    assert store.cancel("missing") is None


def test_restart_requeues_once_then_fails(tmp_path):
    path = tmp_path / "jobs.sqlite"
    store = JobStore(path)
    job_id = new(store)
    store.claim_next()
    store.close()  # the server dies while the job runs
    store = JobStore(path)
    assert store.recover() == {"requeued": 1, "failed": 0}
    job = store.get(job_id)
    assert job.status == "queued" and job.message == REQUEUED
    assert store.claim_next().attempts == 2
    store.close()  # ... and dies again
    store = JobStore(path)
    assert store.recover() == {"requeued": 0, "failed": 1}
    job = store.get(job_id)
    assert job.status == "failed" and job.message == INTERRUPTED and job.finished_at


def test_clean_stop_requeues_without_counting(tmp_path):
    store = JobStore(tmp_path / "jobs.sqlite")
    job_id = new(store)
    store.claim_next()
    store.requeue(job_id, "stopped")
    job = store.get(job_id)
    assert job.status == "queued" and job.attempts == 0 and job.started_at is None


def test_reuse_points_at_the_newest_succeeded_result(tmp_path):
    store = JobStore(tmp_path / "jobs.sqlite")
    assert store.create_reused("kinetostatic", "{}", "{}", "abc") is None
    job_id = new(store, "abc")
    store.claim_next()
    store.finish(job_id, "succeeded", "", zlib.compress(b'{"x": 1}'))
    reused = store.create_reused("kinetostatic", "{}", "{}", "abc")
    assert reused.status == "succeeded" and reused.reused_from == job_id and reused.progress == 1
    assert zlib.decompress(store.result(reused.id)) == b'{"x": 1}'


def test_prune_by_count_and_age_keeps_unfinished(tmp_path):
    store = JobStore(tmp_path / "jobs.sqlite")
    ids = [new(store) for _ in range(5)]
    for _ in range(4):
        job = store.claim_next()
        store.finish(job.id, "succeeded", "")
    assert store.prune(0, 2) == 2  # the two oldest finished jobs go
    assert store.get(ids[0]) is None and store.get(ids[1]) is None and store.get(ids[4]).status == "queued"
    store._db.execute("UPDATE jobs SET finished_at=? WHERE id=?", (time.time() - 40 * 86400, ids[2]))
    assert store.prune(30, 0) == 1 and store.get(ids[2]) is None
    assert store.list(10, 0)[1] == 2


def test_prune_keeps_the_result_of_a_job_that_reuses_a_pruned_one(tmp_path):
    store = JobStore(tmp_path / "jobs.sqlite")
    source = new(store, "abc")
    store.claim_next()
    store.finish(source, "succeeded", "", zlib.compress(b'{"x": 2}'))
    reused = store.create_reused("kinetostatic", "{}", "{}", "abc")
    assert store.prune(0, 1) == 1 and store.get(source) is None
    job = store.get(reused.id)
    assert job.has_result and job.reused_from == source
    assert zlib.decompress(store.result(reused.id)) == b'{"x": 2}'


def test_results_are_read_as_stored_or_inflated(tmp_path):
    """A result stored as its JSON is read back as it is; a zlib-compressed one (the form of older stores and of
    very large results) is inflated to the same text; the worker compresses only beyond COMPRESS_ABOVE_BYTES."""
    from backend.jobs.worker import COMPRESS_ABOVE_BYTES, encode_result

    text = b'{"model":"kinetostatic","scalars":{"x":1.5}}'
    assert result_text(text) == text
    assert result_text(zlib.compress(text, 1)) == text and result_text(zlib.compress(text, 9)) == text
    small = {"series": {"x": [0.1] * 1000}}
    assert encode_result(small) == json.dumps(small, separators=(",", ":")).encode()
    large = {"series": {"x": [0.1] * (COMPRESS_ABOVE_BYTES // 4 + 1)}}  # ",0.1" per value
    blob = encode_result(large)
    assert blob[:1] != b"{" and len(blob) < COMPRESS_ABOVE_BYTES
    assert json.loads(result_text(blob)) == large


def test_watchers_are_told_when_a_job_becomes_final(tmp_path):
    store = JobStore(tmp_path / "jobs.sqlite")
    finished, cancelled, requeued, unwatched = new(store), new(store), new(store), new(store)
    calls = []
    for job_id in (finished, cancelled, requeued, unwatched):
        store.watch(job_id, lambda job_id=job_id: calls.append(job_id))
    store.unwatch(unwatched, store._watchers[unwatched][0])
    for _ in range(4):
        store.claim_next()
    store.requeue(requeued, "stopped")  # not final: no call
    assert calls == []
    assert not store.finish("no such job", "succeeded", "")
    store.finish(finished, "succeeded", "", b"{}")
    store.cancel(cancelled)
    store.cancel(cancelled)  # already final: no second call
    store.finish(unwatched, "failed", "x")
    assert calls == [finished, cancelled]
    assert store._watchers == {requeued: store._watchers[requeued]}  # told watchers are dropped
    store.watch(finished, lambda: calls.append("late"))  # final already: the caller checks, nothing calls it
    store.finish(finished, "failed", "late")
    assert calls == [finished, cancelled]


def test_the_log_is_checkpointed_on_request_not_inside_a_commit(tmp_path):
    store = JobStore(tmp_path / "jobs.sqlite")
    assert store._db.execute("PRAGMA wal_autocheckpoint").fetchone()[0] == 0
    blob = b"{" + b"0" * (8 * 2**20) + b"}"  # 2000 pages: SQLite's own checkpoint would run at 1000
    for _ in range(2):
        job_id = new(store)
        store.claim_next()
        store.finish(job_id, "succeeded", "", blob)
    database = tmp_path / "jobs.sqlite"
    assert store.wal_bytes() > 2 * len(blob) and database.stat().st_size < len(blob)  # both only in the log
    store.checkpoint()
    assert database.stat().st_size > 2 * len(blob)  # copied into the database
    assert result_text(store.result(job_id)) == blob
