import threading

import pytest

from flexbt.record.writer_thread import WriterThread


def test_calls_run_in_the_order_they_were_put_on_another_thread():
    writer, seen = WriterThread(), []
    for k in range(500):
        writer.put(lambda k=k: seen.append((k, threading.current_thread().name)))
    writer.close()
    assert [k for k, _ in seen] == list(range(500))
    assert {name for _, name in seen} == {"flexbt-recorder"}


def test_drain_waits_for_everything_put_before_it():
    writer, seen, gate = WriterThread(), [], threading.Event()
    writer.put(gate.wait)
    writer.put(seen.append, 1)
    threading.Timer(0.05, gate.set).start()
    writer.drain()
    assert seen == [1]
    writer.close()


def test_an_error_is_raised_at_close_and_the_items_after_it_still_run():
    writer, seen = WriterThread(), []
    writer.put(lambda: 1 / 0)
    writer.put(seen.append, "after")
    with pytest.raises(ZeroDivisionError):
        writer.close()
    assert seen == ["after"]


def test_a_closed_writer_takes_no_more_calls():
    writer = WriterThread()
    writer.close()
    writer.drain()  # nothing to wait for
    with pytest.raises(RuntimeError, match="closed"):
        writer.put(print)


def test_a_call_that_drains_from_the_writer_itself_does_not_wait_for_itself():
    writer, seen = WriterThread(), []
    writer.put(lambda: (writer.drain(), seen.append("drained")))
    writer.close()
    assert seen == ["drained"]
